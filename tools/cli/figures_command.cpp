// Placeholder while the `figures` command is being written: registers nothing.
#include "tools/cli/commands.h"

namespace evenmesh::cli {

void register_figures(CLI::App&, int&) {}

}  // namespace evenmesh::cli
