// Placeholder while the `subdivide` command is being written: registers nothing.
#include "tools/cli/commands.h"

namespace evenmesh::cli {

void register_subdivide(CLI::App&, int&) {}

}  // namespace evenmesh::cli
