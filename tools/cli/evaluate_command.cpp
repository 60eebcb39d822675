// `evenmesh evaluate MESH --reference IN --emin A --emax B`: scores any mesh (another remesher's output, say)
// against the surface it was made from, with exactly the metrics of `evenmesh remesh --report`, so that
// evenmesh and its peers are compared by one piece of code. With --feature-angle, it also compares the
// crease curves of the two (coverage of the reference's creases by the mesh's, and the distances both ways).
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/features.h"
#include "engine/stats/curve_distance.h"
#include "engine/stats/distance.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/mesh_info.h"
#include "engine/stats/quality.h"
#include "tools/cli/app.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/repair_input.h"
#include "tools/cli/json_report.h"
#include "tools/cli/validators.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace evenmesh::cli {
namespace {

struct EvaluateArgs {
  std::string mesh, reference, json_path;
  bool json_stdout = false;
  double emin = std::nan(""), emax = std::nan("");
  RelativeTo relative_to = RelativeTo::kAbsolute;
  std::size_t distance_samples = 100000;  // as `remesh --report`, so the figures are comparable
  double feature_angle = std::nan("");    // NaN: no crease comparison
  std::size_t listed_intersections = 0;   // intersecting face pairs of the mesh listed in the JSON
  int threads = 0;
};

/// A mesh file as read, and its halfedge mesh when it is a 2-manifold. A non-manifold file is still
/// described (that is a result worth reporting for a peer's output), it just cannot be scored.
struct Loaded {
  std::string path;
  double bbox_diagonal = 0;
  std::optional<Mesh> mesh;
  TopologySummary topology;
  MeshInfo info;  ///< only filled when the file is not a manifold (the counts and the reason)
};

Loaded load(const std::string& path) {
  Loaded l;
  l.path = path;
  const ReadResult read = read_mesh(path);
  try {
    BuildResult built = build_or_suggest_repair(read.soup, path);
    l.bbox_diagonal = built.report.soup.bbox_diagonal;
    l.topology = summarize_topology(built.mesh);
    l.mesh = std::move(built.mesh);
  } catch (const InputError&) {
    l.info = describe_mesh(read.soup);
    l.bbox_diagonal = l.info.soup.bbox_diagonal;
  }
  return l;
}

Json topology_json(const Loaded& l) {
  Json j;
  j["path"] = l.path;
  j["manifold"] = l.mesh.has_value();
  if (l.mesh) {
    j.update(to_json(l.topology));
  } else {
    j.update(to_json(l.info));  // soup counts, null genus, the error
  }
  j["bbox_diagonal"] = l.bbox_diagonal;
  return j;
}

/// As the remesh report computes it: an edgeless mesh has nothing outside.
double inside_interval_percent(const EdgeLengthStats& l) {
  return l.edges ? 100.0 * double(l.edges - l.bad()) / double(l.edges) : 100.0;
}

/// Face areas and self-intersections of a scored mesh (and of the reference), as the remesh report has them.
struct SurfaceChecks {
  double area = 0;
  SelfIntersections self_intersections;
};

SurfaceChecks surface_checks(const Mesh& mesh, std::size_t listed_pairs = 0) {
  SelfIntersectionOptions options;
  options.max_listed_pairs = listed_pairs;  // 0: the counts only
  return {surface_area(mesh), find_self_intersections(mesh, options)};
}

/// The listed pairs: the two face ids (as in the file, the mesh being built in file order) and where the
/// first face lies (its centroid), so that a person can find the spot in a viewer.
Json intersecting_pairs_json(const Mesh& mesh, const SelfIntersections& si) {
  Json pairs = Json::array();
  for (const FacePair& p : si.pairs) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.position(mesh.from_vertex(Mesh::halfedge(p.first, k))) / 3;
    pairs.push_back(Json{{"faces", {p.first.idx(), p.second.idx()}}, {"at", {c.x(), c.y(), c.z()}}});
  }
  return pairs;
}

/// A mesh's creases as the remesher finds them (mark_features on a copy: it sets flags).
struct Creases {
  std::vector<Vec3> positions;
  std::vector<Segment> segments;
  std::vector<Vec3> corners;
};

Creases find_creases(const Mesh& mesh, const FeatureOptions& options) {
  Mesh marked = mesh;
  const FeatureMarks marks = mark_features(marked, options);
  Creases c;
  c.positions.assign(marked.positions().begin(), marked.positions().end());
  c.segments = feature_segments(marked);
  for (VertexId v : marks.corners) c.corners.push_back(marked.position(v));
  return c;
}

/// The crease curves of the scored mesh against the reference's (--feature-angle DEG). Both are detected
/// by the remesher's rule (mark_features at DEG; corners closer than 2·emin merged) but with a wider net:
/// pieces from 5·emax long (the remesher keeps them from 10·emax) and rough flanks or not, so that the
/// scores count creases the remesher may have dropped. Sampled every emin/4, and compared within tolerance 0.05·L, with
/// L = (emin + emax) / 2. A reference corner is kept when a corner of the mesh lies within the tolerance.
struct FeatureScores {
  double angle = 0, tolerance = 0, spacing = 0, min_curve_length = 0;
  std::size_t input_edges = 0, output_edges = 0;
  CurveDistance distance;  ///< a = the reference's creases, b = the mesh's
  std::size_t input_corners = 0, output_corners = 0, kept_corners = 0;
  double corner_max = 0;  ///< farthest reference corner from its nearest mesh corner (+inf: the mesh has none)
};

FeatureScores feature_scores(const Mesh& mesh, const Mesh& reference, double angle, double emin, double emax) {
  FeatureOptions options;
  options.detect = true;
  options.angle = angle;
  options.min_curve_length = 5 * emax;
  options.max_flank_angle = 180;
  options.min_corner_spacing = 2 * emin;
  const Creases in = find_creases(reference, options), out = find_creases(mesh, options);
  FeatureScores f;
  f.angle = angle;
  f.tolerance = 0.05 * (emin + emax) / 2;
  f.spacing = emin / 4;
  f.min_curve_length = options.min_curve_length;
  f.input_edges = in.segments.size();
  f.output_edges = out.segments.size();
  f.distance = curve_distance({in.positions, in.segments}, {out.positions, out.segments}, f.spacing, f.tolerance);
  f.input_corners = in.corners.size();
  f.output_corners = out.corners.size();
  for (const Vec3& c : in.corners) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vec3& o : out.corners) nearest = std::min(nearest, (o - c).norm());
    f.corner_max = std::max(f.corner_max, nearest);
    if (nearest <= f.tolerance) ++f.kept_corners;
  }
  return f;
}

/// +inf (a side with nothing to measure against) as null, as JSON has no infinity.
Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json curve_json(const OneSidedCurveDistance& d) {
  return Json{{"max", finite_or_null(d.max)},
              {"mean", finite_or_null(d.mean)},
              {"length", d.length},
              {"covered", d.covered},
              {"samples", d.samples}};
}

Json features_json(const FeatureScores& f) {
  return Json{{"angle_deg", f.angle},
              {"tolerance", f.tolerance},
              {"spacing", f.spacing},
              {"min_curve_length", f.min_curve_length},
              {"input_edges", f.input_edges},
              {"output_edges", f.output_edges},
              {"input_length", f.distance.a_to_b.length},
              {"output_length", f.distance.b_to_a.length},
              {"covered", f.distance.a_to_b.covered},
              {"input_to_output", curve_json(f.distance.a_to_b)},
              {"output_to_input", curve_json(f.distance.b_to_a)},
              {"corners", Json{{"input", f.input_corners},
                               {"output", f.output_corners},
                               {"kept", f.kept_corners},
                               {"max_distance", f.input_corners ? finite_or_null(f.corner_max) : Json(0.0)}}}};
}

/// What the text summary needs besides the two meshes.
struct Scores {
  double emin, emax, scale;
  EdgeLengthStats lengths;
  MeshQuality quality;
  SurfaceDistance distance;
  SurfaceChecks mesh, reference;
  std::optional<FeatureScores> features;
};

void print_text(const EvaluateArgs& args, const Loaded& mesh, const Loaded& reference, const Scores& s) {
  const EdgeLengthStats& lengths = s.lengths;
  const MeshQuality& quality = s.quality;
  const SurfaceDistance& distance = s.distance;
  const double emin = s.emin, emax = s.emax, scale = s.scale;
  const std::size_t inside = lengths.edges - lengths.bad();
  const double inside_percent = inside_interval_percent(lengths);
  const double rel = reference.bbox_diagonal > 0 ? 100.0 / reference.bbox_diagonal : 0.0;
  std::printf("%s against %s\n", args.mesh.c_str(), args.reference.c_str());
  std::printf("  interval                      [%.9g, %.9g]", emin, emax);
  if (args.relative_to != RelativeTo::kAbsolute)
    std::printf(" (%g and %g times the reference's %s %.6g)", args.emin, args.emax,
                relative_name(args.relative_to).c_str(), scale);
  std::printf("\n");
  std::printf("  vertices / faces / edges      %zu / %zu / %zu\n", mesh.topology.vertices, mesh.topology.faces,
              mesh.topology.edges);
  std::printf("  inside the interval           %zu of %zu edges (%.3f%%); %zu short, %zu long\n", inside, lengths.edges,
              inside_percent, lengths.short_edges, lengths.long_edges);
  std::printf("  edge length mean/std/min/max  %.6g / %.6g / %.6g / %.6g\n", lengths.mean, lengths.std_dev, lengths.min,
              lengths.max);
  std::printf("  valence 6                     %.2f%% of all vertices, %.2f%% of interior ones\n",
              quality.regular_percent, quality.interior_regular_percent);
  std::printf("  angles min / max              %.2f / %.2f deg\n", quality.min_angle_deg, quality.max_angle_deg);
  std::printf("  Hausdorff                     %.6g (%.3f%% of the reference diagonal)\n", distance.hausdorff(),
              distance.hausdorff() * rel);
  std::printf("  mean distance                 %.6g (%.4f%%)\n", distance.mean(), distance.mean() * rel);
  std::printf("  mesh -> reference max / mean  %.6g / %.6g  (max at %.6g %.6g %.6g)\n", distance.a_to_b.max,
              distance.a_to_b.mean, distance.a_to_b.max_at.x(), distance.a_to_b.max_at.y(),
              distance.a_to_b.max_at.z());
  std::printf("  reference -> mesh max / mean  %.6g / %.6g  (max at %.6g %.6g %.6g)\n", distance.b_to_a.max,
              distance.b_to_a.mean, distance.b_to_a.max_at.x(), distance.b_to_a.max_at.y(),
              distance.b_to_a.max_at.z());
  const std::uint64_t si = s.mesh.self_intersections.count(), si_ref = s.reference.self_intersections.count();
  std::printf("  self-intersections            %llu (reference %llu, created %llu; degenerate faces %llu / %llu)\n",
              (unsigned long long)si, (unsigned long long)si_ref, (unsigned long long)(si > si_ref ? si - si_ref : 0),
              (unsigned long long)s.mesh.self_intersections.degenerate_faces,
              (unsigned long long)s.reference.self_intersections.degenerate_faces);
  std::printf("  area                          %.6g (reference %.6g, ratio %.6f)\n", s.mesh.area, s.reference.area,
              s.reference.area > 0 ? s.mesh.area / s.reference.area : 0.0);
  std::printf("  genus / boundary loops / components   %lld / %zu / %zu (reference %lld / %zu / %zu)\n",
              mesh.topology.genus, mesh.topology.boundary_loops, mesh.topology.components, reference.topology.genus,
              reference.topology.boundary_loops, reference.topology.components);
  if (s.features) {
    const FeatureScores& f = *s.features;
    const CurveDistance& d = f.distance;
    std::printf("  creases (%g deg)              reference %zu edges, length %.6g; mesh %zu edges, length %.6g\n",
                f.angle, f.input_edges, d.a_to_b.length, f.output_edges, d.b_to_a.length);
    std::printf("  creases covered               %.3f%% of the reference's within %.6g of the mesh's (%.3f%% back)\n",
                100 * d.a_to_b.covered, f.tolerance, 100 * d.b_to_a.covered);
    std::printf("  creases ref -> mesh max/mean  %.6g / %.6g\n", d.a_to_b.max, d.a_to_b.mean);
    std::printf("  creases mesh -> ref max/mean  %.6g / %.6g\n", d.b_to_a.max, d.b_to_a.mean);
    std::printf("  crease corners                reference %zu, mesh %zu, kept %zu (farthest %.6g)\n", f.input_corners,
                f.output_corners, f.kept_corners, f.input_corners ? f.corner_max : 0.0);
  }
}

int run_evaluate(const EvaluateArgs& args) {
  check_interval(IntervalArgs{args.emin, args.emax, args.relative_to});
  if (!std::isnan(args.feature_angle) && !(args.feature_angle > 0 && args.feature_angle < 180))
    throw InputError("--feature-angle must be in (0, 180) degrees");

  return run_with_threads(args.threads, [&] {
    const Loaded reference = load(args.reference);
    const Loaded mesh = load(args.mesh);
    if (!reference.mesh) throw InputError("reference " + args.reference + ": " + reference.info.build_error);

    // The interval is resolved on the reference, as `remesh --relative-to` resolves it on its input: the
    // same factors then mean the same absolute interval for every mesh scored against that reference.
    const Interval interval = resolve_interval(IntervalArgs{args.emin, args.emax, args.relative_to}, *reference.mesh,
                                               reference.bbox_diagonal);
    const double emin = interval.emin, emax = interval.emax, scale = interval.scale;

    Json j;
    j["evenmesh_version"] = EVENMESH_VERSION;
    j["command"] = "evaluate";
    j["interval"] = Json{{"emin", emin},
                         {"emax", emax},
                         {"relative_to", relative_name(args.relative_to)},
                         {"emin_factor", args.emin},
                         {"emax_factor", args.emax},
                         {"reference_length", scale}};
    Json ref = topology_json(reference);
    ref["edge_length"] = to_json(edge_length_stats(*reference.mesh, emin, emax));
    j["reference"] = ref;

    Json out = topology_json(mesh);
    if (!mesh.mesh) {
      j["mesh"] = out;
      j["scored"] = false;
      std::fprintf(stderr,
                   "evenmesh: %s is not a 2-manifold (%s); it cannot be scored (--json gives its counts "
                   "and defects)\n",
                   args.mesh.c_str(), mesh.info.build_error.c_str());
    } else {
      const Mesh& m = *mesh.mesh;
      const EdgeLengthStats lengths = edge_length_stats(m, emin, emax);
      const MeshQuality quality = mesh_quality(m);
      DistanceOptions dist_options;
      dist_options.samples_per_direction = args.distance_samples;
      const SurfaceDistance distance = surface_distance(m, *reference.mesh, dist_options);
      const SurfaceChecks checks = surface_checks(m, args.listed_intersections),
                          reference_checks = surface_checks(*reference.mesh);
      const std::size_t inside = lengths.edges - lengths.bad();

      // Keys as in the remesh report's "output", so scripts read both alike.
      out["edge_length"] = to_json(lengths);
      out["short_edges"] = lengths.short_edges;
      out["long_edges"] = lengths.long_edges;
      out["inside_interval_edges"] = inside;
      out["inside_interval_percent"] = inside_interval_percent(lengths);
      out.update(to_json(quality));
      out["area"] = checks.area;
      j["mesh"] = out;
      j["reference"]["area"] = reference_checks.area;
      j["scored"] = true;
      // Relative to the reference's diagonal; "output_to_input" is mesh → reference.
      j["distance"] = to_json(distance, reference.bbox_diagonal);
      j["area_ratio"] = reference_checks.area > 0 ? Json(checks.area / reference_checks.area) : Json(nullptr);
      j["self_intersections"] = self_intersections_json(checks.self_intersections, "mesh",
                                                        reference_checks.self_intersections, "reference", false);
      if (args.listed_intersections > 0)
        j["self_intersections"]["mesh_pairs"] = intersecting_pairs_json(m, checks.self_intersections);
      std::optional<FeatureScores> features;
      if (!std::isnan(args.feature_angle)) {
        features = feature_scores(m, *reference.mesh, args.feature_angle, emin, emax);
        j["features"] = features_json(*features);
      }
      j["same_topology"] = mesh.topology.genus == reference.topology.genus &&
                           mesh.topology.boundary_loops == reference.topology.boundary_loops &&
                           mesh.topology.components == reference.topology.components;

      if (!args.json_stdout)
        print_text(args, mesh, reference,
                   Scores{emin, emax, scale, lengths, quality, distance, checks, reference_checks, features});
    }
    if (args.json_stdout) std::cout << json_text(j) << "\n";
    if (!args.json_path.empty()) write_json(args.json_path, j);
    return mesh.mesh ? int(kExitOk) : int(kExitError);
  });
}

}  // namespace

void register_evaluate(CLI::App& app, int& status) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* cmd =
      app.add_subcommand("evaluate", "Score a mesh against a reference surface with the metrics of the remesh report");
  cmd->add_option("mesh", a->mesh, "Mesh to score (.obj, .ply, .off, .stl)")->required();
  cmd->add_option("--reference", a->reference, "The surface it should approximate (e.g. the remesher's input)")
      ->required();
  cmd->add_option("--emin", a->emin, "Shortest allowed edge length (absolute unless --relative-to)")->required();
  cmd->add_option("--emax", a->emax, "Longest allowed edge length (absolute unless --relative-to)")->required();
  cmd->add_option("--relative-to", a->relative_to,
                  "Make --emin/--emax factors of the REFERENCE's mean edge length or bounding-box diagonal")
      ->transform(relative_to_choice());
  // `--json` alone prints to stdout; `--json FILE` writes the file (and keeps the text summary).
  CLI::Option* json = cmd->add_option("--json", a->json_path,
                                      "Write the scores as JSON to FILE; without FILE, print JSON instead of text")
                          ->expected(0, 1);
  cmd->add_option("--distance-samples", a->distance_samples, "Surface samples per direction for the distances")
      ->capture_default_str();
  cmd->add_option("--feature-angle", a->feature_angle,
                  "Also compare the creases sharper than DEG degrees of the mesh and the reference (as remesh "
                  "--feature-angle finds them, pieces from 5 emax long, rough or not): coverage within "
                  "0.05·(emin+emax)/2 and distances both ways")
      ->type_name("DEG");
  cmd->add_option("--listed-intersections", a->listed_intersections,
                  "List up to N intersecting face pairs of the mesh in the JSON (self_intersections.mesh_pairs: "
                  "face ids and the first face's centroid; a degenerate face is listed paired with itself)")
      ->capture_default_str();
  cmd->add_option("-t,--threads", a->threads, "Worker threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, kMaxThreads));
  cmd->callback([a, json, &status] {
    a->json_stdout = json->count() > 0 && a->json_path.empty();
    status = run_evaluate(*a);
  });
}

}  // namespace evenmesh::cli
