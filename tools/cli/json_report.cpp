#include "tools/cli/json_report.h"

#include "engine/io/mesh_io.h"
#include "engine/stats/edge_stats.h"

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
  return Json{
      {"valence6_percent", q.regular_percent}, {"valence6_interior_percent", q.interior_regular_percent},
      {"min_angle_deg", q.min_angle_deg},      {"max_angle_deg", q.max_angle_deg},
      {"mean_aspect_ratio", q.mean_aspect},    {"valence_histogram", valence_histogram_json(q.valence_histogram)}};
}

Json to_json(const OneSidedDistance& d) {
  return Json{{"max", d.max},
              {"max_at", Json::array({d.max_at.x(), d.max_at.y(), d.max_at.z()})},
              {"mean", d.mean},
              {"rms", d.rms},
              {"samples", d.samples}};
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

Json interval_json(double emin, double emax, const std::string& relative_to, double emin_factor, double emax_factor,
                   double reference_length) {
  return Json{{"emin", emin},
              {"emax", emax},
              {"relative_to", relative_to},
              {"emin_factor", emin_factor},
              {"emax_factor", emax_factor},
              {"reference_length", reference_length}};
}

Json interval_counts_json(const EdgeLengthStats& lengths) {
  return Json{{"edge_length", to_json(lengths)},
              {"short_edges", lengths.short_edges},
              {"long_edges", lengths.long_edges},
              {"inside_interval_percent",
               lengths.edges ? 100.0 * double(lengths.edges - lengths.bad()) / double(lengths.edges) : 100.0}};
}

Json remesh_stats_json(const RemeshStats& stats, const RemeshOptions& options) {
  Json j;
  j["o_iter"] = stats.o_iter;
  j["o_cpp"] = stats.o_cpp;
  j["o_enforce"] = stats.o_enforce;
  j["o_final"] = stats.o_final;
  j["best_iteration"] = stats.best_iteration;
  j["extra_iterations"] = stats.extra_iterations;
  j["replayed_iterations"] = stats.replayed_iterations;
  j["divergence"] =
      Json{{"vertex_limit", stats.vertex_limit},
           {"vertex_budget", stats.vertex_budget},
           {"relaxed_after_iteration", stats.relaxed_after_iteration},
           {"relaxed_because", stats.relaxed_because.empty() ? Json(nullptr) : Json(stats.relaxed_because)},
           {"stopped_at_iteration", stats.diverged_at_iteration}};
  std::size_t reverted_moves = 0, unfolded_moves = 0;
  for (const IterationRecord& r : stats.log) {
    reverted_moves += r.reverted_moves;
    unfolded_moves += r.unfolded_moves;
  }
  j["fold_guard"] = Json{{"undone_moves", unfolded_moves}};
  j["features"] = Json{{"edges", stats.feature_edges},
                       {"detected_edges", stats.detected_feature_edges},
                       {"curve_vertices", stats.feature_curve_vertices},
                       {"corners", stats.feature_corners},
                       {"user_edges", stats.user_feature_edges},
                       {"user_corners", stats.user_corners},
                       {"dropped_short_edges", stats.dropped_feature_edges},
                       {"dropped_rough_edges", stats.rough_feature_edges},
                       {"merged_corners", stats.merged_feature_corners},
                       {"loops_shorter_than_3_emin", stats.short_feature_loops},
                       {"opened_wedges", stats.opened_wedges},
                       {"wedge_edges", stats.wedge_edges},
                       {"joined_ends", stats.joined_feature_ends},
                       {"cone_tips", stats.cone_tips},
                       {"angle_deg", options.features.detect ? Json(options.features.angle) : Json(nullptr)}};
  if (stats.feature_edges > 0) {
    const RemeshStats::FeatureFidelity& f = stats.feature_fidelity;
    j["features"]["curves"] = Json{{"input_length", f.input_length},
                                   {"output_length", f.output_length},
                                   {"output_to_input_max", f.output_to_input_max},
                                   {"output_to_input_mean", f.output_to_input_mean},
                                   {"input_to_output_max", f.input_to_output_max},
                                   {"input_to_output_mean", f.input_to_output_mean},
                                   {"tolerance", f.tolerance},
                                   {"covered_fraction", f.covered},
                                   {"edges_outside_interval", f.edges_outside}};
  }
  j["thin_parts"] = Json{{"faces_thinner_than_emin", stats.thin_faces},
                         {"area_thinner_than_emin", stats.thin_area},
                         {"guarded_faces", stats.guarded_faces},
                         {"reverted_moves", reverted_moves}};
  const auto pass_json = [](const PostProcessStats& s, double seconds) {
    return Json{{"listed_edges", s.listed_edges},
                {"solved_regions", s.solved_regions},
                {"cg_iterations", s.cg_iterations},
                {"crossing_reverts", s.crossing_reverts},
                {"bad_before", s.bad_before},
                {"bad_after", s.bad_after},
                {"seconds", seconds}};
  };
  const EnforceStats& en = stats.enforce;
  j["postprocess"] = Json{{"tangent_pass", pass_json(stats.constrained, stats.postprocess_times.tangent)},
                          {"enforcement", Json{{"rounds", en.rounds},
                                               {"moves", en.moves},
                                               {"flips", en.flips},
                                               {"collapses", en.collapses},
                                               {"splits", en.splits},
                                               {"curve_recounts", en.curve_recounts},
                                               {"crossing_refusals", en.crossing_refusals},
                                               {"local_retry", en.local_retry},
                                               {"unguarded_retry", en.unguarded_retry},
                                               {"unguarded_taken_back", en.unguarded_taken_back},
                                               {"bad_before", en.bad_before},
                                               {"bad_after", en.bad_after},
                                               {"seconds", stats.postprocess_times.enforce}}},
                          {"free_pass", pass_json(stats.free, stats.postprocess_times.free)},
                          {"returned_to_surface", stats.returned_to_surface},
                          {"off_surface_vertices", stats.off_surface_vertices},
                          {"partly_returned_to_surface", stats.partly_returned_to_surface},
                          {"curve_fit_moves", stats.curve_fit_moves},
                          {"returns_reverted", stats.returns_reverted},
                          {"plain_post_process", stats.plain_post_process},
                          {"fit", Json{{"enabled", options.fit.enabled},
                                       {"rounds", stats.fit.rounds},
                                       {"input_samples", stats.fit.input_samples},
                                       {"output_samples", stats.fit.output_samples},
                                       {"moved_vertices", stats.fit.moved_vertices},
                                       {"held_moves", stats.fit.held_moves},
                                       {"crossing_drops", stats.fit.crossing_drops},
                                       {"mean_move", stats.fit.mean_move},
                                       {"max_move", stats.fit.max_move},
                                       {"sample_distance_before", stats.fit.sample_distance_before},
                                       {"sample_distance_last", stats.fit.sample_distance_last},
                                       {"seconds", stats.postprocess_times.fit}}},
                          {"untangle", Json{{"rounds", stats.untangle.rounds},
                                            {"moves", stats.untangle.moves},
                                            {"flips", stats.untangle.flips},
                                            {"collapses", stats.untangle.collapses},
                                            {"self_intersections_before", stats.untangle.before},
                                            {"self_intersections_after", stats.untangle.after},
                                            {"seconds", stats.postprocess_times.untangle}}}};
  Json iterations = Json::array();
  for (const IterationRecord& r : stats.log)
    iterations.push_back(Json{{"iteration", r.iteration},
                              {"vertices", r.vertices},
                              {"out_of_interval", r.lengths.bad()},
                              {"seconds", r.seconds},
                              {"stellar", r.times.stellar},
                              {"valence", r.times.valence},
                              {"smoothing", r.times.smoothing},
                              {"projection", r.times.projection}});
  j["iterations"] = iterations;
  j["threads"] = stats.threads;
  return j;
}

Json stage_times_json(const RemeshStats& stats) {
  return Json{{"setup", stats.times.setup},           {"stellar", stats.times.stellar},
              {"valence", stats.times.valence},       {"smoothing", stats.times.smoothing},
              {"projection", stats.times.projection}, {"postprocess", stats.times.postprocess}};
}

Json out_of_interval_json(const Mesh& mesh, std::span<const HalfedgeId> bad, double emin, std::size_t max_listed) {
  Json list = Json::array();
  for (std::size_t i = 0; i < bad.size() && i < max_listed; ++i) {
    const HalfedgeId h = bad[i];
    const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    const double len = edge_length(mesh, h);
    list.push_back(Json{{"edge", h.idx()},
                        {"v0", a.idx()},
                        {"v1", b.idx()},
                        {"p0", {mesh.position(a).x(), mesh.position(a).y(), mesh.position(a).z()}},
                        {"p1", {mesh.position(b).x(), mesh.position(b).y(), mesh.position(b).z()}},
                        {"length", len},
                        {"why", len < emin ? "short" : "long"}});
  }
  return list;
}

std::string json_text(const Json& json) { return json.dump(2, ' ', false, Json::error_handler_t::replace); }

void write_json(const std::filesystem::path& path, const Json& json) {
  write_file_atomically(path, json_text(json) + "\n");
}

}  // namespace evenmesh::cli
