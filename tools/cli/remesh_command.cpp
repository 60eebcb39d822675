// `evenmesh remesh IN -o OUT --emin A --emax B ...`: the interval remesher with its report and log.
#include "engine/core/error.h"
#include "engine/geometry/self_intersection.h"
#include "engine/stats/curve_distance.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/smooth/linear.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"
#include "tools/cli/app.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/feature_input.h"
#include "tools/cli/json_report.h"
#include "tools/cli/remesh_report.h"
#include "tools/cli/process_info.h"
#include "tools/cli/repair_input.h"
#include "tools/cli/terminal.h"
#include "tools/cli/validators.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

namespace evenmesh::cli {
namespace {

/// Inputs from this size on get heap_for_memory() (the remesher's own memory-saving choices start there too).
constexpr std::uint32_t kLargeMeshFaces = 1'000'000;

struct RemeshArgs {
  std::string input, output, report, log;
  double emin = std::nan(""), emax = std::nan("");
  RelativeTo relative_to = RelativeTo::kAbsolute;
  RemeshOptions options;
  bool quiet = false;
  std::size_t distance_samples = 100000;
  double max_faces = 2e8;  // refuse a predicted output above this unless --force
  bool force = false;
  std::size_t listed_edges = 1000;
  bool write_features = false;              // feature edges into the output (OBJ `l` lines, PLY `edge` element)
  std::string features_file, corners_file;  // user-given feature edges and corners (input vertex indices)
  RepairArgs repair;
};

std::string csv_log(const RemeshStats& stats) {
  std::ostringstream os;
  os.precision(10);
  os << "iteration,vertices,faces,mean,std,min,max,short,long,bad,eimin,eimax,splits,collapses,flips,reverted_moves,"
        "seconds,"
        "stellar_s,valence_s,smoothing_s,projection_s,unfolded_moves\n";
  for (const IterationRecord& r : stats.log) {
    os << r.iteration << ',' << r.vertices << ',' << r.faces << ',' << r.lengths.mean << ',' << r.lengths.std_dev << ','
       << r.lengths.min << ',' << r.lengths.max << ',' << r.lengths.short_edges << ',' << r.lengths.long_edges << ','
       << r.lengths.bad() << ',' << r.eimin << ',' << r.eimax << ',' << r.splits << ',' << r.collapses << ',' << r.flips
       << ',' << r.reverted_moves << ',' << r.seconds << ',' << r.times.stellar << ',' << r.times.valence << ','
       << r.times.smoothing << ',' << r.times.projection << ',' << r.unfolded_moves << '\n';
  }
  return os.str();
}

std::map<std::string, Smoother> smoother_names() {
  return {{"explicit", Smoother::kExplicit},
          {"linear-ldlt", Smoother::kLinearLdlt},
          {"linear-cg", Smoother::kLinearCg},
          {"linear-cholmod", Smoother::kLinearCholmod}};
}

std::string smoother_name(Smoother s) {
  for (const auto& [name, value] : smoother_names())
    if (value == s) return name;
  return "unknown";
}

/// Edges inside [emin, emax] that rounding the coordinates to float (what PLY and STL hold by default) puts
/// outside: an edge can end within a float's rounding of emin or emax.
std::size_t edges_outside_after_float_rounding(const Mesh& mesh, double emin, double emax) {
  std::vector<std::array<float, 3>> stored(mesh.vertex_capacity());
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    const Vec3& p = mesh.position(VertexId(v));
    stored[v] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  }
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < mesh.halfedge_capacity(); ++i) {
    const HalfedgeId h(i);
    if (mesh.is_deleted(h) || !mesh.is_edge_representative(h)) continue;
    const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
    const double exact = (mesh.position(b) - mesh.position(a)).norm();
    if (exact < emin || exact > emax) continue;
    const auto& fa = stored[a.idx()];
    const auto& fb = stored[b.idx()];
    const double dx = double(fb[0]) - double(fa[0]), dy = double(fb[1]) - double(fa[1]),
                 dz = double(fb[2]) - double(fa[2]);
    const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
    n += length < emin || length > emax;
  }
  return n;
}

Json parameters_json(const RemeshArgs& a) {
  const RemeshOptions& o = a.options;
  return Json{{"iterations", o.iterations},
              {"max_extra_iterations", o.max_extra_iterations},
              {"rings", o.rings},
              {"relax_period", o.relax_period},
              {"threads_requested", o.threads},
              {"boundary", o.boundary == BoundaryMode::kFixed ? "fixed" : "resample"},
              {"priority", o.stellar.priority == EdgePriority::kRelativeDeviation ? "deviation"
                           : o.stellar.priority == EdgePriority::kLongFirst       ? "long-first"
                                                                                  : "index"},
              {"marking", o.stellar.marking == MarkPolicy::kSplitEndpoints ? "split-endpoints"
                          : o.stellar.marking == MarkPolicy::kChangedStars ? "stars"
                                                                           : "endpoints"},
              {"smoother", smoother_name(o.smoothing.smoother)},
              {"fold_damping_deg", o.smoothing.fold_damping_start < 90
                                       ? Json::array({o.smoothing.fold_damping_start, o.smoothing.fold_damping_end})
                                       : Json(nullptr)},
              {"fold_guard_deg", Json{{"smoothing", o.fold_guard_angle},
                                      {"flips", o.valence.max_turn_deg},
                                      {"collapses", o.stellar.collapse_max_turn_deg}}},
              {"postprocess", o.postprocess.enabled},
              {"cg_tolerance", o.postprocess.cg_tolerance}};
}

int run_remesh(RemeshArgs& args) {
  const auto t_total = Clock::now();
  install_interrupt_handler();
  // Validate what can be validated before reading anything.
  check_interval(IntervalArgs{args.emin, args.emax, args.relative_to});
  if (args.options.smoothing.smoother == Smoother::kLinearCholmod && !linear_smoothing_has_cholmod())
    throw InputError("--smoother linear-cholmod: this build has no CHOLMOD (SuiteSparse was not found)");
  const MeshFormat output_format = format_from_path(args.output);
  if (args.write_features && output_format != MeshFormat::kObj && output_format != MeshFormat::kPly)
    throw InputError("--write-features: " + std::string(format_name(output_format)) +
                     " cannot hold feature edges; write .obj or .ply");
  check_writable(args.output, "output");
  check_writable(args.report, "report");
  check_writable(args.log, "log");
  RemeshOptions& options = args.options;

  auto t = Clock::now();
  double t_read = 0, t_build = 0;
  double scale = 1;  // of the interval: the length --relative-to names, on the (first) repaired input
  InputMesh prepared = [&] {
    const ReadResult read = read_mesh(args.input);  // the soup is dropped once the mesh is built
    t_read = seconds_since(t);
    t = Clock::now();
    InputMesh in = build_input_for_interval(read.soup, args.input, args.repair,
                                            IntervalArgs{args.emin, args.emax, args.relative_to}, scale);
    BuildResult& b = in.built;
    // User-given features: the input's own (OBJ `l` lines, a PLY `edge` element), then --features and --corners.
    add_feature_edges(options.features, b.mesh, b.vertex_map, edges_of_built_soup(in, read.feature_edges, args.input),
                      args.input);
    if (!args.features_file.empty())
      add_feature_edges(options.features, b.mesh, b.vertex_map,
                        edges_of_built_soup(in, read_index_file(args.features_file, 2), args.features_file),
                        args.features_file);
    if (!args.corners_file.empty())
      add_corners(options.features, b.vertex_map,
                  corners_of_built_soup(in, read_index_file(args.corners_file, 1), args.corners_file),
                  args.corners_file);
    if (in.repair) in.repair->soup = {};  // built: only the report is used from here on
    t_build = seconds_since(t);
    return in;
  }();
  BuildResult& built = prepared.built;
  Mesh& input = built.mesh;  // moved into remesh() below; only its statistics are used afterwards
  const TopologySummary input_topology = summarize_topology(input);
  const double input_mean = mean_edge_length(input);
  const double diagonal = built.report.soup.bbox_diagonal;
  if (!std::isfinite(diagonal) || !std::isfinite(input_mean)) {
    double largest = 0;
    for (const Vec3& p : input.positions()) largest = std::max(largest, p.cwiseAbs().maxCoeff());
    std::ostringstream os;
    os << args.input << ": coordinates up to " << largest
       << " in absolute value are too large: the mesh's lengths and areas overflow in double precision (its "
       << "bounding-box diagonal is " << diagonal << "); scale it down";
    throw InputError(os.str());
  }

  options.emin = args.emin * scale;
  options.emax = args.emax * scale;
  check_options(options);

  const double m = 0.5 * (options.emin + options.emax);
  const double input_area = surface_area(input);
  const double predicted_faces = input_area / (std::sqrt(3.0) / 4 * m * m);
  if (!args.quiet) {
    if (prepared.repair)
      std::fprintf(stderr, "evenmesh: repair: %s\n", repair_summary(prepared.repair->report).c_str());
    std::fprintf(stderr, "evenmesh: %s: %zu vertices, %zu faces, mean edge %.6g\n", args.input.c_str(),
                 input_topology.vertices, input_topology.faces, input_mean);
    std::fprintf(stderr, "evenmesh: interval [%.9g, %.9g] (absolute units", options.emin, options.emax);
    if (args.relative_to != RelativeTo::kAbsolute)
      std::fprintf(stderr, "; %g and %g times the input's %s %.6g", args.emin, args.emax,
                   relative_name(args.relative_to).c_str(), scale);
    std::fprintf(stderr, "); about %.0f output faces expected\n", predicted_faces);
  }
  if (predicted_faces > args.max_faces && !args.force) {
    std::ostringstream os;
    os << "the interval [" << options.emin << ", " << options.emax << "] would give about ";
    if (predicted_faces < 1e15)
      os << std::llround(predicted_faces);
    else
      os << predicted_faces;
    os << " faces (limit " << std::llround(args.max_faces) << "); check the units (lengths are absolute unless "
       << "--relative-to is given) or pass --force";
    throw InputError(os.str());
  }

  // From the size where the remesher saves memory (RemeshOptions::best_mesh, auto) the process does too.
  if (input.num_faces() >= kLargeMeshFaces) heap_for_memory();
  const EdgeLengthStats input_lengths = edge_length_stats(input, options.emin, options.emax);
  // The sampled Hausdorff distance costs about a BVH build and a query per sample: only for the report.
  // remesh() consumes the input (one mesh less at the peak) and hands back a compact snapshot of it for that.
  const bool want_distance = !args.report.empty();
  options.keep_input = want_distance;
  // The report's self-intersection counts: the input's now, while nothing else is held (the count's ~40 bytes
  // per face then stay below the run's peak), the output's after the distance, with the input released.
  SelfIntersectionOptions si_options;
  si_options.max_listed_pairs = 0;
  SelfIntersections input_si, output_si;
  double t_input_checks = 0;
  if (want_distance) {
    t = Clock::now();
    input_si = find_self_intersections(input, si_options);
    t_input_checks = seconds_since(t);
  }

  ProgressPrinter printer(args.quiet);
  RemeshResult result;
  t = Clock::now();
  try {
    result = remesh(std::move(input), options, [&](const ProgressEvent& e) { return printer(e); });
  } catch (const Cancelled&) {
    printer.finish();
    std::fprintf(stderr, "evenmesh: interrupted; nothing was written\n");
    return kExitInterrupted;
  } catch (const BudgetExceeded& e) {
    printer.finish();
    const char* raise = e.kind == BudgetExceeded::Kind::kVertices ? "--max-vertices" : "--max-memory";
    std::fprintf(stderr,
                 "evenmesh: error: %s; nothing was written (raise the budget with %s if the run is "
                 "meant to grow that far)\n",
                 e.what(), raise);
    return kExitError;
  }
  const double t_remesh = seconds_since(t);
  printer.finish();
  const RemeshStats& stats = result.stats;
  const Mesh& output = result.mesh;

  // Output statistics (not part of the remeshing time).
  t = Clock::now();
  const EdgeLengthStats lengths = edge_length_stats(output, options.emin, options.emax);
  const TopologySummary output_topology = summarize_topology(output);
  const MeshQuality quality = mesh_quality(output);
  SurfaceDistance distance;
  double output_area = 0;
  if (want_distance) {
    DistanceOptions dist_options;
    dist_options.samples_per_direction = args.distance_samples;
    // Against the snapshot's soup itself: restoring a mesh from it (and copying it into a BVH) was the
    // largest allocation of the run's last phase.
    distance = surface_distance(output, result.input.soup(), dist_options);
    result.input = MeshSnapshot();
    output_si = find_self_intersections(output, si_options);
    output_area = surface_area(output);
  }
  const std::vector<HalfedgeId> bad = out_of_interval_edges(output, options.emin, options.emax);
  const double t_metrics = seconds_since(t) + t_input_checks;

  t = Clock::now();
  // The output is compacted, so its corner array is the index buffer: write it without a soup copy.
  const auto corners = output.corner_vertices();
  const std::vector<Segment> feature_edges = args.write_features ? feature_segments(output) : std::vector<Segment>();
  WriteOptions write_options;
  write_options.edges = feature_edges;
  // The contract holds for the file, not only in memory: where float coordinates would put an edge outside
  // the interval, a PLY gets double coordinates (STL cannot; it is said below).
  const std::size_t float_broken = output_format == MeshFormat::kPly || output_format == MeshFormat::kStl
                                       ? edges_outside_after_float_rounding(output, options.emin, options.emax)
                                       : 0;
  write_options.double_precision = output_format == MeshFormat::kPly && float_broken > 0;
  write_mesh(args.output, output.positions(),
             std::span<const Triangle>(reinterpret_cast<const Triangle*>(corners.data()), corners.size() / 3),
             write_options);
  if (!args.log.empty()) write_file_atomically(args.log, csv_log(stats));
  if (float_broken > 0 && !args.quiet)
    std::fprintf(stderr,
                 output_format == MeshFormat::kPly
                     ? "evenmesh: wrote double coordinates: as floats, %zu edges would round outside the interval\n"
                     : "evenmesh: warning: STL holds floats, and %zu edges round outside the interval in the file; "
                       "write .ply, .obj or .off to keep them inside\n",
                 float_broken);
  const double t_write = seconds_since(t);
  const int status = bad.empty() ? kExitOk : kExitOutOfInterval;

  if (!args.report.empty()) {
    RemeshReportInput in;
    in.stats = &stats;
    in.output = &output;
    in.options = &options;
    in.relative_to = relative_name(args.relative_to);
    in.emin_factor = args.emin;
    in.emax_factor = args.emax;
    in.scale = scale;
    in.input_topology = input_topology;
    in.input_lengths = input_lengths;
    in.input_area = input_area;
    in.repair = prepared.repair ? &prepared.repair->report : nullptr;
    in.distance = &distance;
    in.bbox_diagonal = diagonal;
    in.input_self_intersections = &input_si;
    in.output_self_intersections = &output_si;
    in.remesh_seconds = t_remesh;
    in.listed_edges = args.listed_edges;
    in.output_lengths = &lengths;
    in.output_bad_edges = &bad;
    in.output_topology = &output_topology;
    in.output_quality = &quality;
    in.output_area = &output_area;
    RemeshReportExtras extras;
    extras.exit_status = status;
    extras.input =
        Json{{"path", args.input},
             {"file_vertices", prepared.repair ? prepared.repair->weld_target.size() : built.report.soup.vertices},
             {"dropped_unreferenced_vertices", built.report.dropped_unreferenced_vertices},
             {"bbox_diagonal", diagonal}};
    extras.parameters = parameters_json(args);
    extras.output =
        Json{{"file_coordinates", write_options.double_precision                                           ? "double"
                                  : output_format == MeshFormat::kPly || output_format == MeshFormat::kStl ? "float"
                                                                                                           : "text"},
             {"edges_outside_after_float_rounding", float_broken},
             {"path", args.output}};
    extras.times_before = Json{{"read", t_read}, {"build", t_build}};
    extras.times =
        Json{{"metrics", t_metrics}, {"write", t_write}, {"total", seconds_since(t_total)}, {"cpu", cpu_seconds()}};
    extras.peak_rss_bytes = peak_rss_bytes();
    write_json(args.report, remesh_report(in, extras));
  }

  if (!args.quiet) {
    std::fprintf(stderr,
                 "evenmesh: %zu vertices, %zu faces; edge length mean %.6g std %.6g (min %.6g, max %.6g); "
                 "%.2f%% valence 6\n",
                 output_topology.vertices, output_topology.faces, lengths.mean, lengths.std_dev, lengths.min,
                 lengths.max, quality.regular_percent);
    std::fprintf(stderr,
                 "evenmesh: out-of-interval edges: %zu after the iterations (best iteration %d), %zu after "
                 "the tangent pass, %zu after enforcement, %zu final\n",
                 stats.o_iter, stats.best_iteration, stats.o_cpp, stats.o_enforce, stats.o_final);
    if (stats.extra_iterations > 0)
      std::fprintf(stderr,
                   "evenmesh: ran %d iterations past -n %d: the mesh was still refining (a quarter or more of "
                   "its edges outside the interval, or a tenth and 10 %% fewer than 5 iterations before; "
                   "--max-extra-iterations)\n",
                   stats.extra_iterations, args.options.iterations);
    if (stats.relaxed_after_iteration > 0)
      std::fprintf(stderr,
                   "evenmesh: the iterations did not settle on the input (%s): relaxed after iteration %d, "
                   "the output may lie off the input surface by more than usual\n",
                   stats.relaxed_because.c_str(), stats.relaxed_after_iteration);
    if (stats.short_feature_loops > 0)
      std::fprintf(stderr,
                   "evenmesh: %zu feature loops shorter than 3·emin were not kept (three edges of the "
                   "interval do not fit on them)\n",
                   stats.short_feature_loops);
    if (stats.cone_tips > 0)
      std::fprintf(stderr, "evenmesh: kept %zu cone tips of the input in place (the points of spikes; --no-tips)\n",
                   stats.cone_tips);
    if (stats.dropped_feature_edges + stats.rough_feature_edges > 0)
      std::fprintf(stderr,
                   "evenmesh: %zu sharp edges were not kept as creases: %zu in pieces shorter than 10·emax or "
                   "zigzags, %zu with rough flanks (folds of noise; --max-flank-angle)\n",
                   stats.dropped_feature_edges + stats.rough_feature_edges, stats.dropped_feature_edges,
                   stats.rough_feature_edges);
    if (stats.feature_edges > 0) {
      const RemeshStats::FeatureFidelity& f = stats.feature_fidelity;
      std::fprintf(stderr,
                   "evenmesh: kept %zu feature edges of the input as curves, with %zu corners: the output's "
                   "curves lie within %.3g of the input's, and cover %.1f%% of their length within %.3g\n",
                   stats.feature_edges, stats.feature_corners, f.output_to_input_max, 100 * f.covered, f.tolerance);
      if (f.edges_outside > 0)
        std::fprintf(stderr, "evenmesh: %zu feature edges are outside the interval\n", f.edges_outside);
      if (stats.opened_wedges > 0)
        std::fprintf(stderr, "evenmesh: opened %zu narrow wedges between creases (%zu crease edges not kept)\n",
                     stats.opened_wedges, stats.wedge_edges);
    }
    if (stats.thin_faces > 0 && input_area > 0)
      std::fprintf(stderr,
                   "evenmesh: %.3g%% of the input's area (%zu faces) is thinner than emin, or faces another "
                   "sheet closer than emin: edges there span the gap (report: thin_parts)\n",
                   100 * stats.thin_area / input_area, stats.thin_faces);
    if (stats.diverged_at_iteration > 0)
      std::fprintf(stderr, "evenmesh: the vertex count ran past %zu: stopped after iteration %d, kept iteration %d\n",
                   stats.vertex_limit, stats.diverged_at_iteration, stats.best_iteration);
    if (want_distance)
      std::fprintf(stderr, "evenmesh: Hausdorff distance %.4g (%.3g%% of the bbox diagonal)\n", distance.hausdorff(),
                   100 * distance.hausdorff() / diagonal);
    std::fprintf(stderr, "evenmesh: remeshing took %.2fs on %d threads\n", t_remesh, stats.threads);
    std::fprintf(stderr, "evenmesh: wrote %s", args.output.c_str());
    if (!args.report.empty()) std::fprintf(stderr, ", report %s", args.report.c_str());
    if (!args.log.empty()) std::fprintf(stderr, ", log %s", args.log.c_str());
    std::fprintf(stderr, "\n");
    if (status != kExitOk)
      std::fprintf(stderr, "evenmesh: %zu edges are outside [%.9g, %.9g] (listed in the report)\n", bad.size(),
                   options.emin, options.emax);
  }
  return status;
}

}  // namespace

void register_remesh(CLI::App& app, int& status) {
  auto a = std::make_shared<RemeshArgs>();
  RemeshOptions& o = a->options;
  CLI::App* cmd = app.add_subcommand("remesh", "Remesh so that every edge length lies in [emin, emax]");
  cmd->add_option("input", a->input, "Input mesh (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("-o,--output", a->output, "Output mesh; format from the extension")->required();
  add_job_options(*cmd, a->emin, a->emax, a->relative_to, o);
  cmd->add_option("-t,--threads", o.threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_option("--report", a->report, "Write a JSON report (keys in README.md)");
  cmd->add_option("--log", a->log, "Write a CSV row per iteration");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress or summary on stderr");
  cmd->add_option_function<double>(
         "--feature-angle",
         [&o](double angle) {
           o.features.angle = angle;
           o.features.detect = true;
         },
         "keep as creases, with their corners fixed, the edges whose faces' normals differ by more than DEG "
         "degrees (default 60; pieces shorter than 10 emax or with rough flanks are not kept: README, options)")
      ->type_name("DEG")
      ->check(between(0.0, 180.0));
  cmd->add_flag_callback(
      "--no-features", [&o] { o.features.detect = false; },
      "detect no creases (user-given features are still kept)");
  cmd->add_option("--max-flank-angle", o.features.max_flank_angle,
                  "with detection: drop a detected crease piece whose flanks are rough (the median, over its "
                  "edges, of the sharpest other edge of their faces, itself not sharp, folds by more than DEG "
                  "degrees: scan noise, not a machined crease); 180: keep them")
      ->capture_default_str()
      ->type_name("DEG")
      ->check(between(0.0, 180.0));
  cmd->add_flag_callback(
      "--no-tips", [&o] { o.features.tip_deficit_deg = 0; },
      "do not keep the tips of cones in place (vertices where the surface within emin/2 turns by more than "
      "100 degrees of angle deficit, such as the point of a spike: README, options)");
  cmd->add_flag_callback(
      "--open-wedges", [&o] { o.features.min_wedge_angle = -1; },
      "with --feature-angle: where two detected creases leave a vertex too close in direction "
      "for edges of the interval to follow both, unmark the weaker one near the vertex "
      "(closer to the input at the creases, a few more self-intersections: README, options)");
  add_repair_options(*cmd, a->repair, true, true);
  cmd->add_option("--features", a->features_file,
                  "feature edges to keep: a text file of vertex index pairs (0-based, in the input's order), "
                  "one pair per line (an OBJ input's 'l' lines are read too)");
  cmd->add_option("--corners", a->corners_file,
                  "vertices to keep in place: a text file of vertex indices (0-based), one per line");
  cmd->add_flag("--write-features", a->write_features,
                "write the output's feature edges with it: OBJ 'l' lines, or a PLY 'edge' element");

  auto* adv = cmd;  // advanced options, grouped in --help
  const std::string g = "Method variants (docs/method.md §6)";
  adv->add_option("--priority", o.stellar.priority, "[A1] edge order of the stellar operations")
      ->transform(choice(std::map<std::string, EdgePriority>{{"deviation", EdgePriority::kRelativeDeviation},
                                                             {"long-first", EdgePriority::kLongFirst},
                                                             {"index", EdgePriority::kIndex}}))
      ->group(g);
  adv->add_option("--marking", o.stellar.marking,
                  "[A2] vertices marked after an operation (default split-endpoints: stars for collapses, endpoints "
                  "for splits; see README)")
      ->transform(choice(std::map<std::string, MarkPolicy>{{"split-endpoints", MarkPolicy::kSplitEndpoints},
                                                           {"stars", MarkPolicy::kChangedStars},
                                                           {"endpoints", MarkPolicy::kEndpoints}}))
      ->group(g);
  adv->add_option("--placement-target", o.stellar.placement_target, "[A3] length target of the placement")
      ->transform(choice(std::map<std::string, PlacementTarget>{{"intermediate", PlacementTarget::kIntermediate},
                                                                {"final", PlacementTarget::kFinal}}))
      ->group(g);
  adv->add_option("--placement", o.stellar.placement, "[A4] placement search")
      ->transform(choice(std::map<std::string, PlacementSearch>{{"optimal", PlacementSearch::kOptimal},
                                                                {"midpoint", PlacementSearch::kMidpoint}}))
      ->group(g);
  adv->add_flag("!--no-collapse-guard", o.stellar.collapse_geometric_guard, "[A5] allow collapses that fold faces")
      ->group(g);
  adv->add_flag("--long-edge-guard", o.stellar.collapse_long_edge_guard, "[A5] refuse collapses creating long edges")
      ->group(g);
  adv->add_option("--boundary", o.boundary, "[A6] boundary treatment")
      ->transform(choice(
          std::map<std::string, BoundaryMode>{{"resample", BoundaryMode::kResample}, {"fixed", BoundaryMode::kFixed}}))
      ->group(g);
  adv->add_option("--valence-rule", o.valence.rule, "[A7] valence deviation (default absolute; see README)")
      ->transform(choice(
          std::map<std::string, ValenceRule>{{"absolute", ValenceRule::kAbsolute}, {"squared", ValenceRule::kSquared}}))
      ->group(g);
  adv->add_flag("--valence-sectors", o.valence.sector_targets,
                "judge a crease vertex's valence side by side (each side's faces against its angle / 60°), not by "
                "its total against 6 (docs/method.md §2.2)")
      ->group(g);
  adv->add_option("--flip-sweeps", o.valence.max_sweeps, "[A7] maximum flip sweeps")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(g);
  adv->add_flag("!--no-flip-guard", o.valence.geometric_guard, "[A7] allow flips that fold faces")->group(g);
  adv->add_option("--normals", o.smoothing.normals, "[A8] vertex normal weighting")
      ->transform(choice(
          std::map<std::string, NormalWeighting>{{"angle", NormalWeighting::kAngle}, {"area", NormalWeighting::kArea}}))
      ->group(g);
  adv->add_option("--smoother", o.smoothing.smoother,
                  "low-pass filter: the paper's explicit k-ring filter, or the linear-system baseline of "
                  "docs/method.md §2.3 solved with Eigen LDL^T, Eigen CG or CHOLMOD (when built with SuiteSparse)")
      ->transform(choice(smoother_names()))
      ->group(g);
  adv->add_option("--smoothing-sweeps", o.smoothing.sweeps, "[A9] filter sweeps per iteration")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(g);
  adv->add_option("--lambda", o.smoothing.lambda, "[A9] filter step (0, 1]")
      ->capture_default_str()
      ->check(above(0) & between(0, 1))
      ->group(g);
  adv->add_option_function<std::vector<double>>(
         "--fold-damping",
         [&o](const std::vector<double>& deg) {
           o.smoothing.fold_damping_start = deg[0];
           o.smoothing.fold_damping_end = deg[1];
         },
         "scale the filter's step down where two neighbours on opposite sides of a vertex rise out of its "
         "tangent plane by more than START degrees, to nothing from END degrees on (default 35,70: slits narrower "
         "than emin stay open; docs/method.md §2.3, bench/README.md)")
      ->type_name("START,END")
      ->expected(2)
      ->delimiter(',')
      ->check(between(0.0, 90.0))
      ->group(g);
  adv->add_flag_callback(
         "--no-fold-damping", [&o] { o.smoothing.fold_damping_start = 90; },
         "the paper's filter, the full step everywhere")
      ->group(g);
  adv->add_option("--projection", o.projection.mode, "[A11] projection")
      ->transform(choice(std::map<std::string, ProjectionMode>{{"closest", ProjectionMode::kClosestPoint},
                                                               {"normal-ray", ProjectionMode::kNormalRay}}))
      ->group(g);
  adv->add_option("--initial-best", o.initial_best, "[A13] saved mesh before the first iteration")
      ->transform(
          choice(std::map<std::string, InitialBest>{{"none", InitialBest::kNone}, {"input", InitialBest::kInput}}))
      ->group(g);
  adv->add_option("--best-mesh", o.best_mesh,
                  "how the best iteration's mesh is kept: a copy (snapshot), or only its number, the iterations "
                  "being run again when a later one was worse (recompute: no copy in memory, same output); "
                  "auto: recompute from 1M input faces on")
      ->transform(choice(std::map<std::string, BestMesh>{
          {"auto", BestMesh::kAuto}, {"snapshot", BestMesh::kSnapshot}, {"recompute", BestMesh::kRecompute}}))
      ->group(g);
  adv->add_option("--on-divergence", o.on_divergence,
                  "when the iterations diverge or stall on the input: relax (go on with the reference replaced by "
                  "the mesh every 10 iterations) or stop (at a runaway vertex count, with the best mesh so far)")
      ->transform(choice(std::map<std::string, DivergenceAction>{{"relax", DivergenceAction::kRelax},
                                                                 {"stop", DivergenceAction::kStop}}))
      ->group(g);
  adv->add_option("--divergence-factor", o.divergence_factor,
                  "the vertex count counts as runaway past this many times the densest mesh the interval allows")
      ->capture_default_str()
      ->check(above(0))
      ->group(g);
  adv->add_option("--max-vertices", o.max_vertices,
                  "stop the run (exit 1, nothing written) when the mesh holds more vertices than this (default 0: "
                  "8 times the densest mesh the interval allows on the input, or the input if denser)")
      ->capture_default_str()
      ->group(g);
  adv->add_option("--max-memory", o.max_memory_bytes,
                  "stop the run (exit 1, nothing written) when the process holds more memory than this: bytes, "
                  "or with a suffix K, M, G (powers of 1024); 0 (default): no limit")
      ->transform(CLI::AsSizeValue(false))
      ->group(g);
  adv->add_option("--crossing-guard-reach", o.crossing_guard_reach,
                  "where the input has a facing sheet within this many emax (thin parts, narrow gaps), smoothing "
                  "moves that put a face through another are undone (0: no check)")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(g);
  adv->add_option("--fold-guard", o.fold_guard_angle,
                  "undo the smoothing and projection moves that make two neighbouring faces turn by more than DEG "
                  "degrees where they turned by less (docs/method.md, \"Fidelity to the input\"; 180: off)")
      ->capture_default_str()
      ->check(between(0.0, 180.0))
      ->group(g);
  adv->add_option("--flip-fold-guard", o.valence.max_turn_deg,
                  "refuse the valence flips that make an edge of their quad turn by more than DEG degrees where it "
                  "turned by less (180: off)")
      ->capture_default_str()
      ->check(between(0.0, 180.0))
      ->group(g);
  adv->add_option("--collapse-fold-guard", o.stellar.collapse_max_turn_deg,
                  "refuse the collapses that turn a face by more than DEG degrees (180: off)")
      ->capture_default_str()
      ->check(between(0.0, 180.0))
      ->group(g);
  adv->add_flag_callback(
         "--no-fold-guard",
         [&o] {
           o.fold_guard_angle = 180;
           o.valence.max_turn_deg = 180;
           o.stellar.collapse_max_turn_deg = 180;
         },
         "the paper's iterations: no fold guard on the smoothing, the flips or the collapses")
      ->group(g);
  const std::string gp = "Post-processing";
  adv->add_flag("!--no-postprocess", o.postprocess.enabled,
                "skip the paper's conjugate-gradient passes (tangent and free); the interval enforcement, the "
                "fit and the untangling still run (--no-enforce, --no-fit, --no-untangle)")
      ->group(gp);
  adv->add_flag("!--no-fit", o.fit.enabled,
                "keep every vertex on the input surface: skip the fit that moves vertices a little off it so that "
                "the output straddles the input instead of lying under it (docs/method.md, \"Fitting\")")
      ->group(gp);
  adv->add_option("--fit-rounds", o.fit.rounds, "rounds of the fit, each pairing the samples again")
      ->capture_default_str()
      ->check(at_least(1))
      ->group(gp);
  adv->add_flag("!--no-fit-crossing-guard", o.fit.intersection_guard,
                "let the fit make moves whose faces cross a face they did not cross (by default dropped; "
                "docs/method.md, \"Fitting\")")
      ->group(gp);
  adv->add_flag("!--no-untangle", o.untangle.enabled,
                "skip the last stage, which removes self-intersections by moves and flips that keep the interval")
      ->group(gp);
  adv->add_option("--post-target", o.postprocess.target, "[A14] mesh to post-process")
      ->transform(choice(std::map<std::string, PostProcessTarget>{{"best", PostProcessTarget::kBest},
                                                                  {"last", PostProcessTarget::kLast}}))
      ->group(gp);
  adv->add_option("--post-tangent-passes", o.postprocess.constrained_passes, "tangent-plane passes")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(gp);
  adv->add_option("--post-free-passes", o.postprocess.free_passes, "free passes")
      ->capture_default_str()
      ->check(at_least(0))
      ->group(gp);
  adv->add_flag("!--no-skip-good", o.postprocess.skip_good_edges, "also solve listed edges that became good")
      ->group(gp);
  adv->add_option("--post-rings", o.postprocess.star_rings, "n of the edge star S_n(e) (1..10)")
      ->capture_default_str()
      ->check(between(1, kMaxRings, "its cost grows with n squared"))
      ->group(gp);
  adv->add_option("--post-star", o.postprocess.star, "[A15] region around an edge")
      ->transform(choice(std::map<std::string, EdgeStarMode>{{"iterated", EdgeStarMode::kIteratedStar},
                                                             {"endpoint-distance", EdgeStarMode::kEndpointDistance}}))
      ->group(gp);
  adv->add_option("--post-priority", o.postprocess.priority, "[A16] neighbourhood counted by the priority")
      ->transform(choice(std::map<std::string, PostPriority>{{"touching", PostPriority::kTouching},
                                                             {"inside", PostPriority::kInside}}))
      ->group(gp);
  adv->add_option("--cg", o.postprocess.cg, "[A17] conjugate-gradient update")
      ->transform(choice(
          std::map<std::string, CgVariant>{{"pr", CgVariant::kPolakRibierePlus}, {"fr", CgVariant::kFletcherReeves}}))
      ->group(gp);
  adv->add_option("--cg-iterations", o.postprocess.max_cg_iterations, "CG iterations per region")
      ->capture_default_str()
      ->check(at_least(1))
      ->group(gp);
  adv->add_option_function<double>(
         "--cg-tolerance", [&o](double t) { o.postprocess.cg_tolerance = o.enforce.cg_tolerance = t; },
         "CG of the post-processing and enforcement regions stops when the gradient is this fraction of its start")
      ->check(between(0.0, 1.0))
      ->default_val(o.postprocess.cg_tolerance)
      ->group(gp);
  adv->add_flag("!--no-monotone", o.postprocess.monotone,
                "keep region solutions that add bad edges (the paper's literal rule)")
      ->group(gp);
  adv->add_flag("--reproject", o.postprocess.reproject, "[A18] project onto the reference after post-processing")
      ->group(gp);
  const std::string ge = "Interval enforcement (after the tangent pass; not in the paper)";
  adv->add_flag("!--no-enforce", o.enforce.enabled, "skip the interval enforcement")->group(ge);
  adv->add_option("--enforce-rounds", o.enforce.max_rounds, "enforcement rounds")->capture_default_str()->group(ge);
  adv->add_option("--enforce-margin", o.enforce.margin, "target band inset, fraction of emax - emin")
      ->capture_default_str()
      ->group(ge);
  adv->add_flag("!--no-enforce-topology", o.enforce.topology, "no flips or collapses during enforcement")->group(ge);
  adv->add_flag("!--no-enforce-crossing-guard", o.enforce.intersection_guard,
                "let the enforcement make fixes that cross nearby faces (by default refused while another fix is left; "
                "docs/method.md, \"Fidelity to the input\")")
      ->group(ge);
  adv->add_option("--free-max-offset", o.enforce.free_max_offset,
                  "the last-resort enforcement keeps vertices within this many emin of the input surface, and "
                  "goes farther only for edges it leaves outside (0: no bound)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(ge);
  const std::string gr = "Report and safety";
  adv->add_option("--distance-samples", a->distance_samples, "surface samples per direction for the Hausdorff distance")
      ->capture_default_str()
      ->group(gr);
  adv->add_option("--max-faces", a->max_faces, "refuse when the predicted output has more faces (see --force)")
      ->capture_default_str()
      ->group(gr);
  adv->add_flag("--force", a->force, "run even above --max-faces")->group(gr);
  adv->add_option("--listed-edges", a->listed_edges, "out-of-interval edges listed in the report")
      ->capture_default_str()
      ->group(gr);
  adv->add_flag("--validate", o.validate_each_iteration, "check the mesh invariants after every stage (slow)")
      ->group(gr);
  cmd->callback([a, &status] { status = run_remesh(*a); });
}

}  // namespace evenmesh::cli
