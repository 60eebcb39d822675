// `evenmesh repair IN -o OUT`: the input made an oriented 2-manifold (what --repair does before remeshing),
// written alone, with what was done on stderr and, with --report, as JSON.
#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/repair.h"
#include "tools/cli/commands.h"
#include "tools/cli/json_report.h"
#include "tools/cli/process_info.h"
#include "tools/cli/repair_input.h"
#include "tools/cli/validators.h"

#include <cstdio>
#include <string>

namespace evenmesh::cli {
namespace {

struct RepairCommandArgs {
  std::string input, output, report;
  bool ascii = false;
  RepairArgs repair;
  IntervalArgs interval;  // optional: with --emin and --emax, components too small for it are dropped
};

int run_repair(const RepairCommandArgs& a) {
  const MeshFormat format = format_from_path(a.output);
  check_writable(a.output, "output");
  check_writable(a.report, "report");
  const ReadResult read = read_mesh(a.input);
  RepairResult repaired;
  if (a.interval.emin > 0) check_interval(a.interval);
  if (a.interval.emin > 0) {
    // As remesh --repair does: the interval relative to the repaired input, then components too small for it.
    RepairArgs repair = a.repair;
    repair.enabled = true;
    double scale = 1;
    repaired = std::move(*build_input_for_interval(read.soup, a.input, repair, a.interval, scale).repair);
  } else {
    try {
      repaired = repair_soup(read.soup, a.repair.options);
    } catch (const InputError& e) {
      throw InputError(a.input + ": " + e.what());
    }
  }
  // Feature edges the file carries go along, on every copy of their vertices (OFF and STL cannot hold them).
  std::vector<std::array<std::uint32_t, 2>> edges;
  if (!read.feature_edges.empty() && (format == MeshFormat::kObj || format == MeshFormat::kPly))
    for (const auto& e : map_edges_through_repair(repaired, read.feature_edges))
      if (e[0] != kInvalidIndex && e[1] != kInvalidIndex && e[0] != e[1]) edges.push_back(e);
  WriteOptions options;
  options.binary = !a.ascii;
  options.double_precision = true;  // the positions are the input's: keep them exactly
  options.edges = edges;
  write_mesh(a.output, repaired.soup, options);
  const SoupReport after = analyze_soup(repaired.soup);
  std::fprintf(stderr, "evenmesh: repair: %s\n", repair_summary(repaired.report).c_str());
  std::fprintf(stderr, "evenmesh: wrote %s (%zu vertices, %zu triangles, %zu components, %zu boundary loops)\n",
               a.output.c_str(), repaired.soup.positions.size(), repaired.soup.triangles.size(), after.components,
               after.boundary_loops);
  if (!read.feature_edges.empty() && edges.empty())
    std::fprintf(stderr, "evenmesh: %s holds no feature edges: the input's %zu were not written\n",
                 std::string(format_name(format)).c_str(), read.feature_edges.size());
  if (!a.report.empty()) {
    Json j;
    j["evenmesh_version"] = EVENMESH_VERSION;
    j["command"] = "repair";
    j["input"] =
        Json{{"path", a.input}, {"vertices", read.soup.positions.size()}, {"faces", read.soup.triangles.size()}};
    j["output"] = Json{{"path", a.output},
                       {"vertices", repaired.soup.positions.size()},
                       {"faces", repaired.soup.triangles.size()},
                       {"components", after.components},
                       {"boundary_loops", after.boundary_loops},
                       {"boundary_edges", after.boundary_edges},
                       {"feature_edges", edges.size()}};
    j["repair"] = repair_json(repaired.report);
    write_json(a.report, j);
  }
  return kExitOk;
}

}  // namespace

void register_repair(CLI::App& app, int& status) {
  auto a = std::make_shared<RepairCommandArgs>();
  CLI::App* cmd =
      app.add_subcommand("repair",
                         "Make a mesh an oriented 2-manifold (weld, drop bad faces, cut non-manifold edges, split "
                         "non-manifold vertices, orient) and write it: what remesh --repair does first");
  cmd->add_option("input", a->input, "Input mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("-o,--output", a->output, "Repaired mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("--report", a->report, "Write what was repaired as JSON (keys in README.md)");
  cmd->add_flag("--ascii", a->ascii, "ASCII PLY/STL instead of binary");
  add_repair_options(*cmd, a->repair, false, true);
  auto* emin =
      cmd->add_option("--emin", a->interval.emin,
                      "The interval the mesh will be remeshed to, shortest edge: with --emax, the components too "
                      "small for it are dropped, as remesh --repair does (absolute unless --relative-to)")
          ->check(above(0.0));
  auto* emax =
      cmd->add_option("--emax", a->interval.emax, "The interval's longest edge (with --emin)")->check(above(0.0));
  emin->needs(emax);
  emax->needs(emin);
  cmd->add_option("--relative-to", a->interval.relative_to,
                  "Make --emin/--emax factors of the repaired input's mean edge length or bounding-box diagonal")
      ->transform(relative_to_choice());
  cmd->callback([a, &status] { status = run_repair(*a); });
}

}  // namespace evenmesh::cli
