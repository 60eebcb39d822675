#pragma once
// The subcommands of `evenmesh`. Each registers its options on the CLI11 app and returns the exit status
// through the callback it installs.

#include <CLI/CLI.hpp>

namespace evenmesh::cli {

/// Exit statuses shared by every subcommand (documented in README.md).
enum ExitStatus : int {
  kExitOk = 0,
  kExitError = 1,          ///< bad input, unreadable or unwritable file, invalid parameter
  kExitUsage = 2,          ///< the command line itself is malformed (CLI11)
  kExitOutOfInterval = 3,  ///< remesh finished, but some output edges are outside [emin, emax]
  kExitInterrupted = 130,  ///< stopped by Ctrl-C / SIGTERM; nothing was written
};

void register_info(CLI::App& app, int& status);
void register_remesh(CLI::App& app, int& status);
void register_convert(CLI::App& app, int& status);
void register_dual(CLI::App& app, int& status);       // tools/cli/dual_command.cpp
void register_figures(CLI::App& app, int& status);    // tools/cli/figures_command.cpp
void register_subdivide(CLI::App& app, int& status);  // tools/cli/subdivide_command.cpp
void register_scaling(CLI::App& app, int& status);    // tools/cli/scaling_command.cpp

}  // namespace evenmesh::cli
