// `evenmesh info FILE [--json]`: what is in a mesh file, including what is wrong with it.
#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/stats/mesh_info.h"
#include "tools/cli/commands.h"
#include "tools/cli/json_report.h"
#include "tools/cli/repair_input.h"

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

namespace evenmesh::cli {
namespace {

struct InfoArgs {
  std::string path;
  bool json = false;
  RepairArgs repair;
};

void print_defect(const char* name, const DefectCount& d) {
  if (d.count == 0) return;
  std::printf("  %-30s %zu (first:", name, d.count);
  for (auto id : d.first) std::printf(" %u", id);
  std::printf(")\n");
}

void print_text(const std::string& path, const ReadResult& read, const MeshInfo& info) {
  const SoupReport& s = info.soup;
  std::printf("%s (%s", path.c_str(), std::string(format_name(read.report.format)).c_str());
  if (!read.report.encoding.empty()) std::printf(", %s", read.report.encoding.c_str());
  std::printf(")\n");
  std::printf("  file vertices / faces          %zu / %zu\n", s.vertices, s.faces);
  if (info.manifold) {
    const TopologySummary& t = info.topology;
    std::printf("  vertices / faces / edges       %zu / %zu / %zu\n", t.vertices, t.faces, t.edges);
    std::printf("  boundary loops / edges         %zu / %zu\n", t.boundary_loops, t.boundary_edges);
    std::printf("  components                     %zu\n", t.components);
    std::printf("  euler characteristic / genus   %lld / %lld\n", t.euler_characteristic, t.genus);
  } else {
    std::printf("  NOT a 2-manifold: %s\n", info.build_error.c_str());
    std::printf("  edges                          %zu\n", s.edges);
    std::printf("  boundary loops / edges         %zu / %zu\n", s.boundary_loops, s.boundary_edges);
    std::printf("  components                     %zu\n", s.components);
    std::printf("  genus                          n/a (not a 2-manifold)\n");
  }
  print_defect("unreferenced vertices", s.unreferenced_vertices);
  print_defect("faces with a repeated vertex", s.repeated_index_faces);
  print_defect("duplicate faces", s.duplicate_faces);
  print_defect("zero-area faces", s.zero_area_faces);
  print_defect("non-manifold edges", s.non_manifold_edges);
  print_defect("non-manifold vertices", s.non_manifold_vertices);
  print_defect("inconsistently oriented edges", s.inconsistent_edges);
  if (read.report.polygons_triangulated)
    std::printf("  polygons triangulated          %zu (into %zu triangles)\n", read.report.polygons_triangulated,
                read.report.triangles_from_polygons);
  if (read.report.strip_triangles)
    std::printf("  triangles from strips          %zu (%zu degenerate dropped)\n", read.report.strip_triangles,
                read.report.strip_degenerate_dropped);
  const EdgeLengthStats& e = info.edge_lengths;
  std::printf("  edge length min/mean/std/max   %.6g / %.6g / %.6g / %.6g\n", e.min, e.mean, e.std_dev, e.max);
  std::printf("  bounding-box diagonal          %.6g\n", s.bbox_diagonal);
  std::printf("  valence histogram             ");
  for (std::size_t v = 0; v < info.valence_histogram.size(); ++v)
    if (info.valence_histogram[v]) std::printf(" %zu:%zu", v, info.valence_histogram[v]);
  std::printf("\n");
  for (const auto& note : read.report.notes) std::printf("  note: %s\n", note.c_str());
}

int run_info(const InfoArgs& args) {
  ReadResult read = read_mesh(args.path);
  std::optional<RepairReport> repair;
  if (args.repair.enabled) {
    RepairResult r;
    try {
      r = repair_soup(read.soup, args.repair.options);
    } catch (const InputError& e) {
      throw InputError(args.path + ": " + e.what());
    }
    repair = r.report;
    read.soup = std::move(r.soup);  // described below as it would be remeshed
  }
  const MeshInfo info = describe_mesh(read.soup);
  if (args.json) {
    Json j;
    j["path"] = args.path;
    j["format"] = std::string(format_name(read.report.format));
    j["encoding"] = read.report.encoding;
    j.update(to_json(info));
    j["read"] = Json{{"polygons_triangulated", read.report.polygons_triangulated},
                     {"triangles_from_polygons", read.report.triangles_from_polygons},
                     {"faces_dropped_too_small", read.report.faces_dropped_too_small},
                     {"strip_triangles", read.report.strip_triangles},
                     {"strip_degenerate_dropped", read.report.strip_degenerate_dropped},
                     {"notes", read.report.notes}};
    j["repair"] = repair ? repair_json(*repair) : Json(nullptr);
    std::cout << json_text(j) << "\n";
  } else {
    print_text(args.path, read, info);
    if (repair) std::printf("  repaired first                 %s\n", repair_summary(*repair).c_str());
  }
  return kExitOk;
}

}  // namespace

void register_info(CLI::App& app, int& status) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a mesh file: counts, topology, defects, edge lengths");
  cmd->add_option("file", args->path, "Mesh file (.obj, .ply, .off, .stl)")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object (keys documented in README.md)");
  add_repair_options(*cmd, args->repair, true, false);
  cmd->callback([args, &status] { status = run_info(*args); });
}

}  // namespace evenmesh::cli
