// Placeholder while the `dual` command is being written: registers nothing.
#include "tools/cli/commands.h"

namespace evenmesh::cli {

void register_dual(CLI::App&, int&) {}

}  // namespace evenmesh::cli
