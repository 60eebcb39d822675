// Placeholder while the `scaling` command is being written: registers nothing.
#include "tools/cli/commands.h"

namespace evenmesh::cli {

void register_scaling(CLI::App&, int&) {}

}  // namespace evenmesh::cli
