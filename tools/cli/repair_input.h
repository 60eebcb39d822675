#pragma once
// The input mesh of a command, built from a file's soup and repaired first when --repair asks for it; the
// repair's options, report and the mapping of user-given input vertex ids through it. Shared by `remesh`,
// `info` and `repair`; the other commands build without repairing but name the way out.

#include "engine/mesh/build.h"
#include "engine/mesh/repair.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/json_report.h"

#include <CLI/CLI.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace evenmesh::cli {

struct RepairArgs {
  bool enabled = false;
  bool keep_narrow = false;  ///< --keep-narrow-components: keep the components too small for the interval
  RepairOptions options;
};

/// --weld-tolerance and --min-component-faces; with `flag`, also --repair (the `repair` command has none);
/// with `interval` (a command that knows an interval), also --keep-narrow-components.
void add_repair_options(CLI::App& cmd, RepairArgs& args, bool flag, bool interval);


struct InputMesh {
  BuildResult built;
  std::optional<RepairResult> repair;  ///< present when the input was repaired
};

/// Builds `soup` (read from `path`), repaired first when `repair.enabled`. Without it, a TopologyError says
/// that --repair exists.
InputMesh build_input(const TriangleSoup& soup, const std::string& path, const RepairArgs& repair);

/// build_input() for a command with an interval. When the repair is on and --keep-narrow-components is not
/// given, the interval is taken relative to that repaired input and the repair runs again with it
/// (RepairOptions::interval_emin/emax), dropping the components too small for it. `scale` receives the scale
/// of the interval: that of the first repaired input, so that dropping a component does not move the interval.
InputMesh build_input_for_interval(const TriangleSoup& soup, const std::string& path, const RepairArgs& repair,
                                   const IntervalArgs& interval, double& scale);

/// build_mesh() for the commands without --repair: a TopologyError names `evenmesh repair`.
BuildResult build_or_suggest_repair(const TriangleSoup& soup, const std::string& path);

/// User-given edges and corners (input vertex ids) as ids of the soup that was built: unchanged without a
/// repair, else through map_edges_through_repair() / repaired_copies(). `what` names the source in errors.
std::vector<std::array<std::uint32_t, 2>> edges_of_built_soup(const InputMesh& input,
                                                              std::span<const std::array<std::uint32_t, 2>> edges,
                                                              const std::string& what);
std::vector<std::array<std::uint32_t, 2>> corners_of_built_soup(const InputMesh& input,
                                                                std::span<const std::array<std::uint32_t, 2>> corners,
                                                                const std::string& what);

/// The report's "repairs" object: counts and first ids of each kind (keys in README.md).
Json repair_json(const RepairReport& r);

/// One line for the log: what the repair did ("nothing to repair" when it did nothing).
std::string repair_summary(const RepairReport& r);

}  // namespace evenmesh::cli
