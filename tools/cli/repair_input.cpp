#include "tools/cli/repair_input.h"

#include "engine/core/error.h"

#include <cmath>

#include <sstream>

namespace evenmesh::cli {

void add_repair_options(CLI::App& cmd, RepairArgs& args, bool flag, bool interval) {
  if (flag)
    cmd.add_flag("--repair", args.enabled,
                 "Repair the input first: weld coincident vertices, drop repeated and degenerate-index faces, cut "
                 "non-manifold edges into sheets, split non-manifold vertices, orient the components");
  cmd.add_option("--weld-tolerance", args.options.weld_tolerance,
                 "Repair: weld vertices closer than this fraction of the bounding-box diagonal (0: identical "
                 "positions only; negative: no welding)")
      ->capture_default_str();
  cmd.add_option("--min-component-faces", args.options.min_component_faces,
                 "Repair: drop components with fewer faces than this")
      ->capture_default_str();
  if (interval)
    cmd.add_flag("--keep-narrow-components", args.keep_narrow,
                 "Repair: keep the components too small for the interval (by default dropped: open ones narrower "
                 "on average than edges of the interval can span, closed ones smaller than a tetrahedron of edge "
                 "emin; docs/method.md, \"Repair\")");
}

InputMesh build_input_for_interval(const TriangleSoup& soup, const std::string& path, const RepairArgs& repair,
                                   const IntervalArgs& interval, double& scale) {
  InputMesh input = build_input(soup, path, repair);
  scale = relative_scale(input.built, interval.relative_to);
  const double emin = interval.emin * scale, emax = interval.emax * scale;
  if (!repair.enabled || repair.keep_narrow ||
      !(std::isfinite(emin) && std::isfinite(emax) && emin > 0 && emax >= emin))
    return input;
  // Repaired again only when a component would be dropped (an O(F) check on the built mesh).
  if (count_components_too_small(input.built.mesh, emin, emax) == 0) return input;
  RepairArgs with_interval = repair;
  with_interval.options.interval_emin = emin;
  with_interval.options.interval_emax = emax;
  InputMesh again = build_input(soup, path, with_interval);
  if (again.repair->report.narrow_components.count > 0) return again;
  return input;  // the same repair: nothing was too small
}

namespace {
const char* const kRepairHint = "; `--repair` (or `evenmesh repair IN -o OUT`) cuts it into manifold sheets";
}  // namespace

InputMesh build_input(const TriangleSoup& soup, const std::string& path, const RepairArgs& repair) {
  InputMesh input;
  if (!repair.enabled) {
    try {
      input.built = build_mesh(soup, {}, path);
    } catch (const TopologyError& e) {
      throw TopologyError(e.what() + std::string(kRepairHint));
    }
    return input;
  }
  try {
    input.repair = repair_soup(soup, repair.options);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  input.built = build_mesh(input.repair->soup, {}, path);
  return input;
}

BuildResult build_or_suggest_repair(const TriangleSoup& soup, const std::string& path) {
  try {
    return build_mesh(soup, {}, path);
  } catch (const TopologyError& e) {
    throw TopologyError(e.what() + std::string("; `evenmesh repair IN -o OUT` writes a repaired copy"));
  }
}

namespace {
/// The copies of input vertex v in the repaired soup; InputError when v is out of range or on no kept face.
std::vector<std::uint32_t> copies_of(const RepairResult& repair, std::uint32_t v, const std::string& what) {
  if (v >= repair.weld_target.size())
    throw InputError(what + ": vertex index " + std::to_string(v) + " out of range (the input has " +
                     std::to_string(repair.weld_target.size()) + " vertices)");
  std::vector<std::uint32_t> copies = repaired_copies(repair, v);
  if (copies.empty()) throw InputError(what + ": vertex " + std::to_string(v) + " is on no face of the repaired input");
  return copies;
}
}  // namespace

std::vector<std::array<std::uint32_t, 2>> edges_of_built_soup(const InputMesh& input,
                                                              std::span<const std::array<std::uint32_t, 2>> edges,
                                                              const std::string& what) {
  if (!input.repair) return {edges.begin(), edges.end()};
  for (const auto& [i, j] : edges) {
    copies_of(*input.repair, i, what);
    copies_of(*input.repair, j, what);
  }
  return map_edges_through_repair(*input.repair, edges);
}

std::vector<std::array<std::uint32_t, 2>> corners_of_built_soup(const InputMesh& input,
                                                                std::span<const std::array<std::uint32_t, 2>> corners,
                                                                const std::string& what) {
  if (!input.repair) return {corners.begin(), corners.end()};
  std::vector<std::array<std::uint32_t, 2>> mapped;
  for (const auto& entry : corners)
    for (std::uint32_t c : copies_of(*input.repair, entry[0], what)) mapped.push_back({c, 0});
  return mapped;
}

Json repair_json(const RepairReport& r) {
  return Json{{"welded_vertices", r.welded_vertices},
              {"repeated_index_faces", defect_json(r.repeated_index_faces)},
              {"duplicate_faces", defect_json(r.duplicate_faces)},
              {"cut_edges", defect_json(r.cut_edges)},
              {"detached_face_sides", r.detached_face_sides},
              {"orientation_cuts", defect_json(r.orientation_cuts)},
              {"split_vertices", defect_json(r.split_vertices)},
              {"added_vertices", r.added_vertices},
              {"flipped_faces", r.flipped_faces},
              {"dropped_components", r.dropped_components},
              {"dropped_component_faces", r.dropped_component_faces},
              {"narrow_components", defect_json(r.narrow_components)},
              {"narrow_component_faces", r.narrow_component_faces},
              {"dropped_faces", defect_json(r.dropped_faces)},
              {"dropped_unreferenced_vertices", r.dropped_unreferenced_vertices},
              {"zero_area_faces", defect_json(r.zero_area_faces)}};
}

std::string repair_summary(const RepairReport& r) {
  std::ostringstream os;
  auto item = [&](std::size_t n, const char* what) {
    if (n == 0) return;
    os << (os.tellp() > 0 ? ", " : "") << n << ' ' << what;
  };
  item(r.welded_vertices, "vertices welded");
  item(r.repeated_index_faces.count, "faces with a repeated vertex dropped");
  item(r.duplicate_faces.count, "duplicate faces dropped");
  item(r.cut_edges.count, "non-manifold edges cut");
  item(r.orientation_cuts.count, "edges cut to orient");
  item(r.split_vertices.count, "vertices split");
  item(r.added_vertices, "vertex copies added");
  item(r.flipped_faces, "faces flipped");
  item(r.dropped_component_faces, "faces of small components dropped");
  item(r.narrow_components.count, "components too small for the interval dropped");
  item(r.dropped_faces.count, "faces dropped that no sheet could keep");
  item(r.dropped_unreferenced_vertices, "unreferenced vertices dropped");
  return os.tellp() > 0 ? os.str() : "nothing to repair";
}

}  // namespace evenmesh::cli
