#pragma once

namespace evenmesh::cli {

/// The most threads `--threads` can ask for (a task arena with more is capped by TBB).
inline constexpr int kMaxThreads = 1024;

/// The whole `evenmesh` command line: parses, runs the subcommand, prints errors, returns the exit status.
int run_cli(int argc, char** argv);

}  // namespace evenmesh::cli
