#pragma once
// The subcommands of `evenmesh`. Each registers its options on the CLI11 app and returns the exit status
// through the callback it installs.

#include "engine/remesh/options.h"
#include "tools/cli/validators.h"

#include <CLI/CLI.hpp>

#include <map>
#include <string>

namespace evenmesh::cli {

/// Exit statuses shared by every subcommand (documented in README.md).
enum ExitStatus : int {
  kExitOk = 0,
  kExitError = 1,          ///< bad input, unreadable or unwritable file, invalid parameter
  kExitUsage = 2,          ///< the command line itself is malformed (CLI11)
  kExitOutOfInterval = 3,  ///< remesh finished, but some output edges are outside [emin, emax]
  kExitInterrupted = 130,  ///< stopped by Ctrl-C / SIGTERM; nothing was written
};

/// An option value chosen by name from `names` (case-insensitive), e.g. `--placement centroid`.
template <class E>
CLI::Transformer choice(const std::map<std::string, E>& names) {
  return CLI::Transformer(names, CLI::ignore_case);
}

/// `--relative-to`: whether --emin/--emax are absolute lengths or factors of a length of the input (the
/// reference mesh for `evaluate`). Shared by remesh, evaluate, scaling and figures.
enum class RelativeTo { kAbsolute, kMeanEdge, kBboxDiagonal };

/// The option value for `r` ("absolute" when no --relative-to was given), as reports print it.
inline std::string relative_name(RelativeTo r) {
  switch (r) {
    case RelativeTo::kMeanEdge:
      return "mean-edge";
    case RelativeTo::kBboxDiagonal:
      return "bbox-diagonal";
    case RelativeTo::kAbsolute:
      break;
  }
  return "absolute";
}

/// The accepted --relative-to values.
inline CLI::Transformer relative_to_choice() {
  return choice(std::map<std::string, RelativeTo>{{"mean-edge", RelativeTo::kMeanEdge},
                                                  {"bbox-diagonal", RelativeTo::kBboxDiagonal}});
}

/// The options that define a remeshing job, shared by `remesh` and `scaling`: the interval (--emin, --emax,
/// --relative-to) and Algorithm 1's n, k and p.
inline void add_job_options(CLI::App& cmd, double& emin, double& emax, RelativeTo& relative_to, RemeshOptions& o) {
  cmd.add_option("--emin", emin, "Shortest allowed edge length (absolute unless --relative-to)")->required();
  cmd.add_option("--emax", emax, "Longest allowed edge length (absolute unless --relative-to)")->required();
  cmd.add_option("--relative-to", relative_to,
                 "Make --emin/--emax factors of the input's mean edge length or "
                 "bounding-box diagonal")
      ->transform(relative_to_choice());
  cmd.add_option("-n,--iterations", o.iterations, "Outer iterations n")->capture_default_str()->check(at_least(0));
  cmd.add_option("--max-extra-iterations", o.max_extra_iterations,
                 "Iterations past n while the mesh is still refining (its mean edge outside the interval, or the "
                 "last iteration the best so far with a quarter of its edges outside, or a tenth and 10 % fewer "
                 "than 5 iterations before): the post-processing is made for a few bad edges (0: exactly n)")
      ->capture_default_str()
      ->check(at_least(0));
  cmd.add_option("-k,--rings", o.rings, "Rings k of the low-pass filter (1..10: the cost grows with k squared)")
      ->capture_default_str()
      ->check(between(1, kMaxRings, "its cost grows with k squared"));
  cmd.add_option("-p,--relax-period", o.relax_period,
                 "Replace the projection reference by the current mesh every p iterations (0: never, the output "
                 "stays on the input; the paper used 10)")
      ->capture_default_str()
      ->check(at_least(0));
}

void register_info(CLI::App& app, int& status);
void register_remesh(CLI::App& app, int& status);
void register_convert(CLI::App& app, int& status);
void register_dual(CLI::App& app, int& status);       // tools/cli/dual_command.cpp
void register_figures(CLI::App& app, int& status);    // tools/cli/figures_command.cpp
void register_subdivide(CLI::App& app, int& status);  // tools/cli/subdivide_command.cpp
void register_scaling(CLI::App& app, int& status);    // tools/cli/scaling_command.cpp
void register_evaluate(CLI::App& app, int& status);   // tools/cli/evaluate_command.cpp
void register_repair(CLI::App& app, int& status);     // tools/cli/repair_command.cpp

}  // namespace evenmesh::cli
