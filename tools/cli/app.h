#pragma once

namespace evenmesh::cli {

/// The whole `evenmesh` command line: parses, runs the subcommand, prints errors, returns the exit status.
int run_cli(int argc, char** argv);

}  // namespace evenmesh::cli
