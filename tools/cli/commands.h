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

}  // namespace evenmesh::cli
