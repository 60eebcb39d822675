#include "tools/cli/json_report.h"

#include "engine/io/mesh_io.h"

namespace evenmesh::cli {

Json to_json(const EdgeLengthStats& s) {
  return Json{{"count", s.edges}, {"mean", s.mean}, {"std", s.std_dev}, {"min", s.min}, {"max", s.max}};
}

Json to_json(const TopologySummary& t) {
  return Json{{"vertices", t.vertices},
              {"faces", t.faces},
              {"edges", t.edges},
              {"boundary_edges", t.boundary_edges},
              {"boundary_loops", t.boundary_loops},
              {"components", t.components},
              {"euler_characteristic", t.euler_characteristic},
              {"genus", t.genus}};
}

Json valence_histogram_json(const std::vector<std::size_t>& histogram) {
  Json h = Json::object();
  for (std::size_t v = 0; v < histogram.size(); ++v)
    if (histogram[v]) h[std::to_string(v)] = histogram[v];
  return h;
}

Json to_json(const MeshQuality& q) {
  return Json{{"valence6_percent", q.regular_percent},
              {"valence6_interior_percent", q.interior_regular_percent},
              {"min_angle_deg", q.min_angle_deg},
              {"max_angle_deg", q.max_angle_deg},
              {"mean_aspect_ratio", q.mean_aspect},
              {"valence_histogram", valence_histogram_json(q.valence_histogram)}};
}

Json to_json(const OneSidedDistance& d) {
  return Json{{"max", d.max}, {"mean", d.mean}, {"rms", d.rms}, {"samples", d.samples}};
}

Json to_json(const SurfaceDistance& d, double bbox_diagonal) {
  const double rel = bbox_diagonal > 0 ? 1.0 / bbox_diagonal : 0.0;
  return Json{{"hausdorff", d.hausdorff()},
              {"hausdorff_relative", d.hausdorff() * rel},
              {"mean", d.mean()},
              {"mean_relative", d.mean() * rel},
              {"output_to_input", to_json(d.a_to_b)},
              {"input_to_output", to_json(d.b_to_a)}};
}

Json defect_json(const DefectCount& d) { return Json{{"count", d.count}, {"first", d.first}}; }

Json defects_json(const SoupReport& r) {
  return Json{{"unreferenced_vertices", defect_json(r.unreferenced_vertices)},
              {"repeated_index_faces", defect_json(r.repeated_index_faces)},
              {"duplicate_faces", defect_json(r.duplicate_faces)},
              {"zero_area_faces", defect_json(r.zero_area_faces)},
              {"non_manifold_edges", defect_json(r.non_manifold_edges)},
              {"non_manifold_vertices", defect_json(r.non_manifold_vertices)},
              {"inconsistently_oriented_edges", defect_json(r.inconsistent_edges)}};
}

Json self_intersections_json(const SelfIntersections& made, const char* made_key, const SelfIntersections& from,
                             const char* from_key, bool from_first) {
  const auto pair = [&](std::uint64_t m, std::uint64_t f) {
    return from_first ? Json{{from_key, f}, {made_key, m}} : Json{{made_key, m}, {from_key, f}};
  };
  const std::uint64_t m = made.count(), f = from.count();
  Json j = pair(m, f);
  j["created"] = m > f ? m - f : 0;
  j["degenerate_faces"] = pair(made.degenerate_faces, from.degenerate_faces);
  return j;
}

Json to_json(const MeshInfo& info) {
  Json j;
  j["file_vertices"] = info.soup.vertices;
  j["file_faces"] = info.soup.faces;
  j["manifold"] = info.manifold;
  if (info.manifold) {
    j["vertices"] = info.topology.vertices;
    j["faces"] = info.topology.faces;
    j["edges"] = info.topology.edges;
    j["boundary_edges"] = info.topology.boundary_edges;
    j["boundary_loops"] = info.topology.boundary_loops;
    j["components"] = info.topology.components;
    j["euler_characteristic"] = info.topology.euler_characteristic;
    j["genus"] = info.topology.genus;
  } else {
    // Counted on the soup: no halfedge mesh exists, genus is undefined.
    j["vertices"] = info.soup.vertices - info.soup.unreferenced_vertices.count;
    j["faces"] = info.soup.faces;
    j["edges"] = info.soup.edges;
    j["boundary_edges"] = info.soup.boundary_edges;
    j["boundary_loops"] = info.soup.boundary_loops;
    j["components"] = info.soup.components;
    j["euler_characteristic"] = nullptr;
    j["genus"] = nullptr;
    j["error"] = info.build_error;
  }
  j["defects"] = defects_json(info.soup);
  if (info.manifold)
    j["repairs"] = Json{{"dropped_repeated_index_faces", info.build.dropped_repeated_index_faces},
                        {"dropped_duplicate_faces", info.build.dropped_duplicate_faces},
                        {"dropped_unreferenced_vertices", info.build.dropped_unreferenced_vertices},
                        {"reoriented_faces", info.build.reoriented_faces}};
  j["edge_length"] = to_json(info.edge_lengths);
  j["valence_histogram"] = valence_histogram_json(info.valence_histogram);
  j["bbox_diagonal"] = info.soup.bbox_diagonal;
  return j;
}

std::string json_text(const Json& json) { return json.dump(2, ' ', false, Json::error_handler_t::replace); }

void write_json(const std::filesystem::path& path, const Json& json) {
  write_file_atomically(path, json_text(json) + "\n");
}

}  // namespace evenmesh::cli
