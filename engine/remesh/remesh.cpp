// Algorithm 1 of the interval remeshing method (the paper's §3; docs/method.md §2 and §2.6).
#include "engine/remesh/remesh.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/core/process_memory.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/build.h"
#include "engine/mesh/reorder.h"
#include "engine/mesh/snapshot.h"
#include "engine/mesh/validate.h"
#include "engine/remesh/corners.h"
#include "engine/remesh/enforce.h"
#include "engine/remesh/fit.h"
#include "engine/remesh/fold_guard.h"
#include "engine/remesh/local_intersections.h"
#include "engine/remesh/postprocess.h"
#include "engine/remesh/projection.h"
#include "engine/remesh/stellar.h"
#include "engine/remesh/thin_parts.h"
#include "engine/geometry/self_intersection.h"
#include "engine/stats/curve_distance.h"
#include "engine/remesh/untangle.h"
#include "engine/remesh/valence.h"
#include "engine/smooth/linear.h"
#include "engine/smooth/tangential.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>  // malloc_trim
#endif

namespace evenmesh {

void check_options(const RemeshOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("invalid remesh option: " + what); };
  if (!std::isfinite(o.emin) || !std::isfinite(o.emax)) fail("emin and emax must be finite numbers");
  if (o.emin <= 0) fail("emin must be > 0 (got " + std::to_string(o.emin) + ")");
  if (o.emax <= o.emin)
    fail("emax must be greater than emin (got emin " + std::to_string(o.emin) + ", emax " + std::to_string(o.emax) +
         ")");
  if (o.iterations < 0) fail("iterations must be >= 0");
  if (o.max_extra_iterations < 0) fail("max_extra_iterations must be >= 0");
  if (o.rings < 1 || o.rings > kMaxRings)
    fail("rings (k) must be between 1 and " + std::to_string(kMaxRings) + " (got " + std::to_string(o.rings) + ")");
  if (o.relax_period < 0) fail("relax period (p) must be >= 0");
  if (o.reference && o.relax_period > 0) fail("a separate reference surface cannot be relaxed (p must be 0)");
  if (o.reference && o.reference->num_faces() == 0) fail("the reference surface has no faces");
  if (o.threads < 0) fail("threads must be >= 0 (0: all cores)");
  if (o.smoothing.sweeps < 0) fail("smoothing sweeps must be >= 0");
  if (!std::isfinite(o.smoothing.lambda) || o.smoothing.lambda <= 0 || o.smoothing.lambda > 1)
    fail("smoothing lambda must be in (0, 1]");
  if (!(o.smoothing.fold_damping_start >= 0) || !(o.smoothing.fold_damping_end >= 0) ||
      (o.smoothing.fold_damping_start < 90 && !(o.smoothing.fold_damping_end > o.smoothing.fold_damping_start)))
    fail("fold damping angles must satisfy 0 <= start < end (degrees; start >= 90 turns it off)");
  if (o.valence.max_sweeps < 0) fail("valence sweeps must be >= 0");
  for (const double deg : {o.fold_guard_angle, o.valence.max_turn_deg, o.stellar.collapse_max_turn_deg})
    if (!(deg >= 0 && deg <= 180)) fail("fold guard angles must be in [0, 180] degrees (180 turns a guard off)");
  if (o.postprocess.constrained_passes < 0 || o.postprocess.free_passes < 0)
    fail("post-processing passes must be >= 0");
  if (o.postprocess.star_rings < 1 || o.postprocess.star_rings > kMaxRings)
    fail("post-processing star rings must be between 1 and " + std::to_string(kMaxRings));
  if (o.postprocess.region_window < 1) fail("post-processing region window must be >= 1");
  if (o.postprocess.max_cg_iterations < 1) fail("post-processing CG iterations must be >= 1");
  if (o.enforce.max_rounds < 0 || o.enforce.relax_sweeps < 0) fail("enforcement rounds and sweeps must be >= 0");
  if (o.fit.rounds < 1) fail("fit rounds must be >= 1");
  if (!(o.fit.samples_per_face > 0 && o.fit.samples_per_face <= 64)) fail("fit samples per face must be in (0, 64]");
  if (!(o.fit.stiffness > 0 && std::isfinite(o.fit.stiffness))) fail("fit stiffness must be > 0");
  if (!(o.fit.max_move > 0 && o.fit.max_move <= 1)) fail("fit max move must be in (0, 1]");
  if (!(o.fit.max_face_turn_deg > 0 && o.fit.max_face_turn_deg <= 90)) fail("fit face turn must be in (0, 90]");
  if (o.fit.cg_iterations < 1) fail("fit CG iterations must be >= 1");
  if (!(o.enforce.margin >= 0 && o.enforce.margin < 0.5)) fail("enforcement margin must be in [0, 0.5)");
  if (!(o.enforce.free_max_offset >= 0) || !std::isfinite(o.enforce.free_max_offset))
    fail("the free enforcement's offset bound must be a finite number >= 0");
  if (!(o.divergence_factor > 0)) fail("divergence factor must be > 0");
  if (!(o.vertex_budget_factor >= 1)) fail("vertex budget factor must be >= 1");
}

namespace {

/// Whether any edge of `mesh` is a feature edge (kEdgeFeature).
bool has_feature_edges(const Mesh& mesh) {
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi)
    if (!mesh.is_deleted(HalfedgeId(hi)) && (mesh.halfedge_flags(HalfedgeId(hi)) & kEdgeFeature)) return true;
  return false;
}

using Clock = std::chrono::steady_clock;

/// Hands the free pages of the heap back to the system: glibc keeps memory freed below the top of its heap
/// resident, so the iterations' scratch would otherwise stay under the post-processing's new allocations
/// (the input surface's BVH first) and count twice in the peak. On a large mesh that lowers the peak; on a
/// smaller one, whose peak is in the iterations, it saves nothing and costs re-faulted pages
/// (bench/README.md, "Large models"); hence only for meshes of at least kReleaseMemoryFaces faces.
constexpr std::uint32_t kReleaseMemoryFaces = 1'000'000;
/// BestMesh::kAuto recomputes instead of copying from this many input faces on: below it a copy is cheap
/// next to the time a replay could cost (job A's best iteration is not always its last).
constexpr std::uint32_t kRecomputeBestFaces = 1'000'000;
void release_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class Remesher {
 public:
  /// Borrows the input (the caller keeps it alive for the run) and copies it into the working mesh.
  Remesher(const Mesh& input, const RemeshOptions& options, const ProgressCallback& progress)
      : options_(options), progress_(progress), input_(&input), work_(input) {}
  /// Takes the input over as the working mesh; a snapshot is kept where the input is needed again.
  Remesher(Mesh&& input, const RemeshOptions& options, const ProgressCallback& progress)
      : options_(options), progress_(progress), work_(std::move(input)) {}

  RemeshResult run() {
    RemeshStats& stats = result_.stats;
    stats.emin = options_.emin;
    stats.emax = options_.emax;
    stats.threads = current_concurrency();

    auto t0 = Clock::now();
    {
      const auto added = apply_user_features(work_, options_.features);
      stats.user_feature_edges = added[0];
      stats.user_corners = added[1];
    }
    if (work_.has_garbage()) work_.compact();
    if (work_.num_faces() == 0) throw InputError("the input mesh has no faces");
    {
      // Lengths and areas must be representable: coordinates near 1e300 overflow their squares.
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (std::uint32_t v = 0; v < work_.vertex_capacity(); ++v) {
        if (work_.is_deleted(VertexId(v)) || work_.is_isolated(VertexId(v))) continue;
        lo = lo.cwiseMin(work_.position(VertexId(v)));
        hi = hi.cwiseMax(work_.position(VertexId(v)));
      }
      if (!std::isfinite((hi - lo).norm())) {
        char largest[32];
        std::snprintf(largest, sizeof largest, "%g", std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()));
        throw InputError(std::string("the input's coordinates are too large: its bounding-box diagonal overflows "
                                     "in double precision (coordinates up to ") +
                         largest + "); scale it down");
      }
    }
    lock_fixed_boundary(work_);
    if (options_.boundary == BoundaryMode::kResample && options_.boundary_corner_angle < 180) {
      for (VertexId v : boundary_corners(work_, options_.boundary_corner_angle, 2 * options_.emax))
        if (!(work_.vertex_flags(v) & kVertexLocked)) corner_positions_.push_back(work_.position(v));
    }
    {
      const FeatureOptions f = feature_options();
      const FeatureMarks marks = mark_features(work_, f);
      stats.feature_edges = marks.edges;
      stats.detected_feature_edges = marks.detected_edges;
      stats.feature_curve_vertices = marks.curve_vertices;
      stats.feature_corners = marks.corners.size();
      stats.dropped_feature_edges = marks.dropped_edges;
      stats.rough_feature_edges = marks.rough_edges;
      stats.merged_feature_corners = marks.merged_corners;
      stats.opened_wedges = marks.opened_wedges;
      stats.wedge_edges = marks.wedge_edges;
      stats.joined_feature_ends = marks.joined_ends;
      stats.short_feature_loops = marks.short_loops;
      for (VertexId v : marks.corners)
        if (!(work_.vertex_flags(v) & kVertexLocked)) corner_positions_.push_back(work_.position(v));
      const std::vector<VertexId> tips = find_cone_tips(work_, f.tip_radius, f.tip_deficit_deg, 2 * options_.emin,
                                                        corner_positions_, f.angle, f.tip_crease_length);
      for (VertexId v : tips)
        if (!(work_.vertex_flags(v) & kVertexLocked)) corner_positions_.push_back(work_.position(v));
      stats.cone_tips = tips.size();
      const std::vector<Segment> segments = feature_segments(work_);
      input_feature_points_.reserve(2 * segments.size());
      for (const Segment& s : segments)
        for (const std::uint32_t v : s) input_feature_points_.push_back(work_.position(VertexId(v)));
    }
    std::sort(corner_positions_.begin(), corner_positions_.end(), lexicographic_less);
    corner_positions_.erase(std::unique(corner_positions_.begin(), corner_positions_.end()), corner_positions_.end());
    lock_corners(work_);
    recompute_best_ = options_.best_mesh == BestMesh::kRecompute ||
                      (options_.best_mesh == BestMesh::kAuto && work_.num_faces() >= kRecomputeBestFaces);
    // A replay must start from the very mesh this run starts from: a restored snapshot has the same faces,
    // corners and twins, but each vertex's outgoing halfedge is chosen anew, and it decides the rotation
    // order every stage walks in.
    if (recompute_best_ && !input_)
      input_vertex_halfedges_.assign(work_.vertex_halfedges().begin(), work_.vertex_halfedges().end());
    if (options_.reference) {
      // A reference of its own, with its creases marked as the input's were; it is the input surface for
      // every stage, also after a back-off (input_reference()). The snapshot is for a replay.
      Mesh marked = *options_.reference;
      if (marked.has_garbage()) marked.compact();
      mark_features(marked, feature_options());
      own_reference_ = std::make_shared<ReferenceSurface>(marked);
      reference_ = own_reference_;
      if (!input_) input_snapshot_ = MeshSnapshot(work_);
    } else if (input_) {
      reference_ = std::make_shared<ReferenceSurface>(work_);
    } else {
      // Taken over: the input's snapshot is the first reference's data (shared, not copied), so keeping
      // it for later (the enforcement, keep_input) costs nothing until the reference is replaced.
      input_snapshot_ = MeshSnapshot(work_);
      reference_ = std::make_shared<ReferenceSurface>(work_, input_snapshot_);
      // After the reference is replaced, the input surface is rebuilt from the snapshot and twins computed
      // from its soup (soup_twins): holding the twins through the iterations cost 12 bytes per face at
      // their peak, restoring a whole mesh instead was the post-processing's peak.
    }
    reset_hints();
    {
      // The report's thin parts (thinner than emin), and the faces the crossing guard watches, if any.
      const double reach = options_.crossing_guard_reach * options_.emax;
      thin_ = find_thin_parts(*reference_, std::max(options_.emin, reach));
      const ThinAreaStats below_emin = thin_area(*reference_, thin_, options_.emin);
      stats.thin_faces = below_emin.faces;
      stats.thin_area = below_emin.area;
      if (reach > 0) stats.guarded_faces = thin_area(*reference_, thin_, reach).faces;
      guard_reach_ = reach;
      if (stats.guarded_faces == 0) thin_ = ThinParts();
    }
    std::optional<BestScore> best;  // the score of the kept candidate (docs/method.md §2.6, as amended below)
    if (options_.initial_best == InitialBest::kInput) {
      best_ = input_ ? MeshSnapshot(work_) : input_snapshot_;  // a copy of a snapshot shares its data
      best_taken_after_ = 0;
      best = score(edge_length_stats(work_, options_.emin, options_.emax), /*grown_past_limit=*/false);
    }
    const double densest = densest_vertex_count();
    const std::size_t vertex_limit = vertex_count_limit(options_.divergence_factor, densest);
    stats.vertex_limit = vertex_limit;
    vertex_budget_ =
        options_.max_vertices > 0 ? options_.max_vertices : vertex_count_limit(options_.vertex_budget_factor, densest);
    stats.vertex_budget = vertex_budget_;
    stats.times.setup = seconds_since(t0);
    report(Stage::kSetup, 0, best ? best->bad : 0);

    int last = 0;  // the last iteration run
    planned_iterations_ = options_.iterations;
    for (int i = 1; i <= planned_iterations_; ++i) {
      const IterationRecord rec = iterate(i);
      last = i;
      stats.log.push_back(rec);
      add_stage_times(rec);
      const bool runaway = rec.vertices > vertex_limit;
      const BestScore sc = score(rec.lengths, runaway);
      const bool improved = !best || sc.better_than(*best);
      // Still refining at the last planned iteration: one more (RemeshOptions::max_extra_iterations). Decided
      // before the snapshot below, which the last iteration does not take.
      if (i == planned_iterations_ && !runaway && !relaxing() &&
          stats.extra_iterations < options_.max_extra_iterations &&
          (!sc.at_density || (improved && still_refining(stats.log)))) {
        ++planned_iterations_;
        ++stats.extra_iterations;
      }
      if (improved) {
        best = sc;
        stats.best_iteration = i;
        // The last iteration needs no copy: work_ is the result (see below). Taking the snapshot one
        // iteration late would save the copy when the next one is better too, but would hold two meshes.
        if (recompute_best_) {
          best_ = MeshSnapshot();  // only the number is kept; replay() recovers the mesh if needed
          best_taken_after_ = -1;
        } else if (i < planned_iterations_ && !runaway) {
          best_ = MeshSnapshot(work_);
          best_taken_after_ = i;
        } else {
          best_ = MeshSnapshot();
        }
      }
      report(Stage::kIteration, i, rec.lengths.bad());
      if (runaway && (relaxing() || options_.on_divergence == DivergenceAction::kStop)) {
        // The vertex count has left every density the interval allows, even on a relaxed reference: stop
        // with the best mesh so far rather than grow until memory runs out.
        stats.diverged_at_iteration = i;
        break;
      }
      if (!relaxing() && options_.on_divergence == DivergenceAction::kRelax &&
          (runaway || stagnant(i, stats.best_iteration, *best))) {
        // The iterations do not settle on the input surface (creases and walls thinner than the edges make
        // the projection pile vertices up): from the next iteration on, the reference is the current mesh,
        // replaced every kBackOffPeriod iterations (the paper's relaxation), as with -p.
        backoff_after_ = i;
        stats.relaxed_after_iteration = i;
        stats.relaxed_because = runaway ? "vertex count past the divergence limit" : "bad edges not decreasing";
      }
    }
    const std::size_t best_bad = best ? best->bad : 0;
    // A replaced reference was only the iterations' projection target; the post-processing works on the
    // input surface (input_reference()).
    if (input_replaced()) reference_.reset();
    if (work_.num_faces() >= kReleaseMemoryFaces) release_free_memory();

    // Post-process the best iteration's mesh: work_ itself when that was the last one (or when asked for
    // the last), else the snapshot, restored in place of the working mesh once that is freed.
    const bool best_is_work = best && stats.best_iteration == last;
    if (!best || (options_.postprocess.target == PostProcessTarget::kLast && !stats.diverged_at_iteration)) {
      stats.best_iteration = last;
    } else if (!best_is_work) {
      if (best_.empty()) {
        replay(stats.best_iteration, best_bad);
      } else {
        work_ = Mesh();
        work_ = best_.restore();
        lock_corners(work_);
      }
    }
    best_ = MeshSnapshot();
    hints_ = {};
    Mesh& target = work_;
    current_ = &target;
    // The edges outside the interval that the post-processing may change: with a frozen boundary not its
    // own, nor those within fixed_boundary_margin of its vertices (whose positions never change).
    EdgeScope scope;
    scope.frozen_boundary = options_.boundary == BoundaryMode::kFixed;
    if (scope.frozen_boundary && options_.fixed_boundary_margin > 0) {
      std::vector<Vec3> rim;
      for (std::uint32_t i = 0; i < target.vertex_capacity(); ++i)
        if (!target.is_deleted(VertexId(i)) && target.is_boundary(VertexId(i))) rim.push_back(target.position(VertexId(i)));
      scope.exempt = std::make_shared<const NearPoints>(rim, options_.fixed_boundary_margin);
    }
    const auto bad_of = [&](const Mesh& m) { return scoped_bad_count(m, options_.emin, options_.emax, scope); };
    stats.o_iter = bad_of(target);
    stats.o_cpp = stats.o_enforce = stats.o_final = stats.o_iter;

    t0 = Clock::now();
    auto t_part = Clock::now();
    const auto lap = [&t_part](double& into) {
      into += seconds_since(t_part);
      t_part = Clock::now();
    };
    // Heartbeats from inside the passes: progress for the user and a cancellation point between their
    // parallel steps (a pass on a large mesh runs for tens of seconds).
    const auto heartbeat = [this](Stage stage, std::size_t bad) -> Checkpoint {
      return [this, stage, bad] { report(stage, 0, bad, /*in_progress=*/true); };
    };
    // The enforcement's heartbeats carry its round and the count the round before it left.
    int enforce_round = 0;
    std::size_t enforce_bad = 0;
    const Checkpoint enforce_heartbeat = [&] {
      report(Stage::kEnforce, 0, enforce_bad, /*in_progress=*/true, enforce_round);
    };
    const std::function<void(int, std::size_t)> on_enforce_round = [&](int round, std::size_t bad) {
      enforce_round = round;
      enforce_bad = bad;
    };
    // A run that backed off to relaxation is post-processed as the paper's relaxed runs are: with a free
    // pass and without the fold guard (PostProcessOptions::fold_guard, free_passes).
    PostProcessOptions post = options_.postprocess;
    EnforceOptions enforce = options_.enforce;
    enforce.scope = post.scope = scope;
    // With creases the surface folds back within a few edges: the moves' crossing check looks farther.
    const bool creases = has_feature_edges(target);
    if (creases) {
      enforce.move_check_rings = std::max(enforce.move_check_rings, 4);
      enforce.whole_mesh_check_free = true;
    }
    if (stats.relaxed_after_iteration > 0) {
      post.fold_guard = enforce.fold_guard = false;
      // A relaxed run's mesh lies off the input by more than the free mode's bound, which would pull it
      // back towards the input (the beetle with --repair then kept 7 edges outside).
      enforce.free_max_offset = 0;
      post.free_passes = std::max(1, post.free_passes);
    }
    // The tangent pass. Its region solves check no crossing (only that no face folds): in the careful run
    // (below) the moves that left the surface crossing itself where it did not are put back
    // (revert_new_crossings, over the whole mesh: a region solve can push a face through a sheet many rings
    // away). On the cheese at 1.5 % the pass had made 3,382 crossing pairs, which the enforcement could only
    // reduce to about 1,000 (bench/README.md, "Careful post-processing").
    const auto tangent_passes = [&](bool careful) {
      if (!post.enabled) return;
      for (int pass = 0; pass < post.constrained_passes; ++pass) {
        std::vector<Vec3> before_pass;
        if (careful) before_pass.assign(target.positions().begin(), target.positions().end());
        PostProcessStats s = postprocess_pass(target, PostPassKind::kTangent, options_.emin, options_.emax, post,
                                              heartbeat(Stage::kPostConstrained, stats.o_iter));
        if (careful) {
          s.crossing_reverts = revert_new_crossings(target, before_pass);
          if (s.crossing_reverts > 0) s.bad_after = bad_of(target);
        }
        accumulate(stats.constrained, s);
        report(Stage::kPostConstrained, 0, s.bad_after);
      }
      stats.o_cpp = stats.o_enforce = bad_of(target);
    };
    // An attempt without the crossing guard is kept only where it leaves fewer edges outside than the mesh
    // had before it (`bad`); else the mesh goes back to where it was: crossings are paid for the interval,
    // never for nothing. (On the cheese at 1 % the chain's unguarded enforcement took 167 edges to 169 and
    // made 12 crossing pairs.) The snapshot is a copy of the mesh, taken only on this last-resort path.
    bool take_back = true;
    int take_backs = 0;  // in this run of the enforcement (the stats of a chain run again are replaced)
    const auto unguarded_attempt = [&](std::size_t bad, const auto& attempt) {
      MeshSnapshot before;
      if (take_back) before = MeshSnapshot(target);  // of the live elements: no compaction, which would change the run
      EnforceStats s = attempt();
      if (target.has_garbage()) target.compact();
      if (take_back && s.bad_after >= bad) {
        target = before.restore();
        s.bad_after = bad;
        ++s.unguarded_taken_back;
        ++take_backs;
      }
      return s;
    };
    // The enforcement and the free passes, as one chain that can run again from the same mesh.
    const auto enforce_chain = [&](const EnforceOptions& chain) {
      if (options_.enforce.enabled && stats.o_cpp > 0) {
        // Onto the input surface, not a relaxed reference: the enforcement should not add geometric error.
        stats.enforce = enforce_interval(target, input_reference(), options_.emin, options_.emax, chain,
                                         /*free=*/false, enforce_heartbeat, on_enforce_round);
        if (target.has_garbage()) target.compact();
        stats.o_enforce = stats.enforce.bad_after;
        if (stats.o_enforce > 0 && chain.margin > kNarrowMargin) {
          // What is left is usually where the band's inset cannot be met (the fans at a corner of a crease,
          // whose angles leave edges little room): again with the band almost the whole interval.
          EnforceOptions narrow = chain;
          narrow.margin = kNarrowMargin;
          const EnforceStats s = enforce_interval(target, input_reference(), options_.emin, options_.emax, narrow,
                                                  /*free=*/false, enforce_heartbeat, on_enforce_round);
          if (target.has_garbage()) target.compact();
          add_enforce(stats.enforce, s);
          stats.o_enforce = stats.enforce.bad_after = s.bad_after;
        }
        if (stats.o_enforce > 0 && chain.intersection_guard) {
          // The interval comes first: what the crossing guard kept from being fixed is fixed without it.
          EnforceOptions unguarded = chain;
          unguarded.margin = kNarrowMargin;
          unguarded.intersection_guard = false;
          const EnforceStats s = unguarded_attempt(stats.o_enforce, [&] {
            return enforce_interval(target, input_reference(), options_.emin, options_.emax, unguarded,
                                    /*free=*/false, enforce_heartbeat, on_enforce_round);
          });
          add_enforce(stats.enforce, s);
          stats.o_enforce = stats.enforce.bad_after = s.bad_after;
        }
        report(Stage::kEnforce, 0, stats.o_enforce);
      }
      lap(stats.postprocess_times.enforce);
      stats.o_final = stats.o_enforce;
      if (options_.postprocess.enabled && stats.o_final > 0) {
        for (int pass = 0; pass < post.free_passes; ++pass) {
          const PostProcessStats s = postprocess_pass(target, PostPassKind::kFree, options_.emin, options_.emax, post,
                                                      heartbeat(Stage::kPostFree, stats.o_enforce));
          accumulate(stats.free, s);
          report(Stage::kPostFree, 0, s.bad_after);
        }
        if (options_.postprocess.reproject) {
          std::vector<Vec3> normals;
          compute_vertex_normals(target, options_.smoothing.normals, normals);
          project_to_reference(target, input_reference(), normals, options_.projection, options_.boundary,
                               options_.emax);
        }
        stats.o_final = bad_of(target);
      }
      lap(stats.postprocess_times.free);
      if (options_.enforce.enabled && stats.o_final > 0) {
        // Last resort, like the paper's free pass but on the band energy: vertices may leave the surface.
        // Guarded first, with the chain's band and then the narrow one, then, for what is still left,
        // without the crossing guard: the interval comes first. (The narrow guarded attempt: on the cheese
        // at 1 % with creases, the last 2 edges had cost 9 self-intersections unguarded.) Each attempt first
        // keeps the vertices near the surface (EnforceOptions::free_max_offset), and runs again unbounded
        // only for the edges that leaves outside.
        EnforceOptions free = chain;
        const double bound = chain.free_max_offset;
        std::vector<double> offsets = {bound};
        if (bound > 0 && chain.unbounded_free_retry) offsets.push_back(0.0);
        const auto free_attempt = [&](double margin, bool guard) {
          for (const double offset : offsets) {
            if (stats.o_final == 0) return;
            free.margin = margin;
            free.intersection_guard = guard;
            free.free_max_offset = offset;
            const auto run = [&] {
              EnforceStats r = enforce_interval(target, input_reference(), options_.emin, options_.emax, free,
                                                /*free=*/true, enforce_heartbeat, on_enforce_round);
              if (target.has_garbage()) target.compact();
              return r;
            };
            const EnforceStats s = guard ? run() : unguarded_attempt(stats.o_final, run);
            add_enforce(stats.enforce, s);
            stats.o_final = s.bad_after;
          }
        };
        if (chain.intersection_guard) {
          free_attempt(chain.margin, true);
          if (chain.margin > kNarrowMargin) free_attempt(kNarrowMargin, true);
          free_attempt(std::min(chain.margin, kNarrowMargin), false);
        } else {
          free_attempt(chain.margin, false);
        }
      }
    };
    std::vector<FacePair> crossings;  // the mesh's intersecting pairs, where a stage counted them last
    bool known_crossings = false;
    // With creases, the crossing guard can leave the last edges where even the unguarded passes after it
    // cannot fix them; then the chain runs again without the guard (the interval comes first): first from
    // where the guarded chain left the mesh, then from the mesh it started from, of which this keeps a
    // snapshot (about 40 bytes per face) for meshes with feature edges, where the guard shapes the creases.
    bool can_retry = false;
    MeshSnapshot before_enforcement;
    EnforceOptions unguarded = enforce;
    unguarded.intersection_guard = false;
    const auto enforce_all = [&] {
      enforce_chain(enforce);
      if (can_retry && stats.o_final > 0) {
        // The unguarded chain only works around the few edges still outside, so the guard's work elsewhere
        // is kept (on camelhead at 0.5 % with creases one edge was left; the whole chain run again
        // unguarded left 19 intersecting pairs, the input has 5).
        const EnforceStats guarded_chain = stats.enforce;
        const std::size_t o_cpp = stats.o_cpp;
        stats.o_cpp = stats.o_final;
        enforce_chain(unguarded);
        stats.o_cpp = o_cpp;
        EnforceStats both = guarded_chain;
        add_enforce(both, stats.enforce);
        both.bad_after = stats.enforce.bad_after;
        both.local_retry = true;
        stats.enforce = both;
      }
      if (can_retry && stats.o_final > 0) {
        // Else again from the start, without the guard; with take-backs, kept only if it leaves fewer edges
        // outside than the local retry did (on the cheese at 2 % both left 1 edge, and the restart had made
        // 248 crossing pairs to the local retry's 60).
        if (target.has_garbage()) target.compact();
        const MeshSnapshot local(target);
        const std::size_t o_enforce = stats.o_enforce, o_final = stats.o_final;
        const EnforceStats local_enforce = stats.enforce;
        const PostProcessStats local_free = stats.free;
        target = before_enforcement.restore();
        stats.free = PostProcessStats();
        enforce_chain(unguarded);
        stats.enforce.local_retry = stats.enforce.unguarded_retry = true;
        if (take_back && stats.o_final >= o_final) {
          target = local.restore();
          EnforceStats both = local_enforce;
          add_enforce(both, stats.enforce);
          both.bad_after = local_enforce.bad_after;
          both.unguarded_retry = true;
          ++both.unguarded_taken_back;
          ++take_backs;
          stats.enforce = both;
          stats.free = local_free;
          stats.o_enforce = o_enforce;
          stats.o_final = o_final;
        }
      }
    };
    // The tangent pass and the enforcement. The careful run puts back the tangent pass's crossings and takes
    // back the unguarded attempts that gain nothing; the plain run does neither.
    const auto post_process = [&](bool careful) {
      take_back = careful;
      take_backs = 0;
      tangent_passes(careful);
      lap(stats.postprocess_times.tangent);
      can_retry = options_.enforce.enabled && enforce.intersection_guard && stats.o_cpp > 0 && creases;
      if (can_retry) {
        if (target.has_garbage()) target.compact();
        before_enforcement = MeshSnapshot(target);
      }
      enforce_all();
      before_enforcement = MeshSnapshot();
    };
    // With the crossing guard the careful run comes first. Putting back a move or taking back an attempt can
    // cost the interval (an unguarded attempt that left no fewer edges outside can have opened the way for
    // the next; the beetle with --repair at 1 % kept 4 edges outside): where the careful run leaves edges
    // outside after either, the plain run goes again from the same mesh, and its result is kept if it
    // leaves fewer. The copy this needs (the mesh itself, so that the plain run starts from exactly the
    // same state) lives for the post-processing's time only.
    const bool careful = enforce.intersection_guard && (post.enabled || options_.enforce.enabled);
    // Without an edge outside, neither run changes the mesh: no copy.
    const bool may_rerun = careful && bad_of(target) > 0;
    Mesh before_post;
    if (may_rerun) before_post = target;
    // The figures a post-processing run sets, to put back those of the run not kept.
    struct Outcome {
      PostProcessStats constrained, free;
      EnforceStats enforce;
      std::size_t o_cpp = 0, o_enforce = 0, o_final = 0;
    };
    const auto outcome = [&] {
      return Outcome{stats.constrained, stats.free, stats.enforce, stats.o_cpp, stats.o_enforce, stats.o_final};
    };
    const auto set_outcome = [&](const Outcome& o) {
      stats.constrained = o.constrained;
      stats.free = o.free;
      stats.enforce = o.enforce;
      stats.o_cpp = o.o_cpp;
      stats.o_enforce = o.o_enforce;
      stats.o_final = o.o_final;
    };
    const Outcome before = outcome();
    post_process(careful);
    if (may_rerun && stats.o_final > 0 && (take_backs > 0 || stats.constrained.crossing_reverts > 0)) {
      Mesh careful_mesh = std::move(target);
      const Outcome careful_outcome = outcome();
      target = std::move(before_post);
      set_outcome(before);
      post_process(false);
      stats.plain_post_process = true;
      if (stats.o_final >= careful_outcome.o_final) {
        target = std::move(careful_mesh);
        set_outcome(careful_outcome);
        stats.plain_post_process = false;
      }
    }
    before_post = Mesh();
    if (options_.postprocess.enabled || options_.enforce.enabled) {
      // The tangent pass moves vertices in their tangent planes and the free passes in 3-D, off the curved
      // input: they go back onto it wherever that keeps the interval.
      std::vector<Vec3> normals;
      compute_vertex_normals(target, options_.smoothing.normals, normals);
      // At creases the surface folds back within a few edges: there the whole mesh is checked too (on the
      // cheese at 1 % with creases the two-ring check let 4 pairs through).
      const ReturnStats r = return_to_reference(target, input_reference(), normals, options_.emin, options_.emax,
                                                /*whole_mesh_check=*/creases);
      stats.off_surface_vertices = r.off_surface - r.returned;
      stats.returned_to_surface = r.returned;
      stats.partly_returned_to_surface = r.partly_returned;
      stats.returns_reverted = r.reverted;
      if (creases) {
        // The creases' chords straddle the input's creases (a hole's rim on the cheese), as the fit below
        // makes the faces straddle the surface; the fit leaves curve vertices where they are.
        stats.curve_fit_moves = fit_curves(target, input_reference(), options_.emin, options_.emax,
                                           /*whole_mesh_check=*/true);
      }
    }
    lap(stats.postprocess_times.enforce);
    if (options_.fit.enabled) {
      if (target.has_garbage()) target.compact();
      stats.fit = fit_to_reference(target, input_reference(), options_.emin, options_.emax, options_.fit,
                                   heartbeat(Stage::kFit, stats.o_final), &crossings);
      known_crossings = options_.fit.intersection_guard && stats.fit.rounds > 0;
      report(Stage::kFit, 0, stats.o_final);
    }
    lap(stats.postprocess_times.fit);
    if (options_.untangle.enabled) {
      // Last, so that nothing moves the vertices afterwards; it keeps the interval as it finds it.
      if (target.has_garbage()) target.compact();
      stats.untangle = untangle(target, input_reference(), options_.emin, options_.emax, options_.untangle,
                                known_crossings ? &crossings : nullptr);
      report(Stage::kEnforce, 0, stats.o_final);
    }
    lap(stats.postprocess_times.untangle);
    stats.times.postprocess = seconds_since(t0);

    result_.mesh = std::move(target);
    if (options_.keep_input) result_.input = input_ ? MeshSnapshot(*input_) : std::move(input_snapshot_);
    current_ = &result_.mesh;
    if (result_.mesh.has_garbage()) result_.mesh.compact();
    unlock_corners(result_.mesh);
    measure_feature_fidelity();
    report(Stage::kDone, 0, stats.o_final);
    return std::move(result_);
  }

 private:
  /// How a candidate mesh for the post-processing ranks (docs/method.md §2.6 keeps the iteration with strictly
  /// fewer bad edges). evenmesh ranks by the fraction of bad edges instead of their count, and prefers a mesh
  /// that has reached the target density (mean edge length inside [emin, emax]) to one that has not: on a
  /// coarse input the first iterations have few edges, hence few bad ones, and a count-based rule kept an
  /// unrefined mesh (docs/method.md, "Fidelity to the input", gives the case).
  /// A mesh grown past the divergence limit ranks below every other.
  struct BestScore {
    bool sane = true;  // not grown past the divergence limit
    bool at_density = false;
    double fraction = 1;  // bad edges / edges
    std::size_t bad = 0;
    [[nodiscard]] bool better_than(const BestScore& o) const {
      if (sane != o.sane) return sane;
      if (at_density != o.at_density) return at_density;
      return fraction < o.fraction;  // strictly: the earlier of two equal ones is kept
    }
  };
  [[nodiscard]] BestScore score(const EdgeLengthStats& l, bool grown_past_limit) const {
    BestScore sc;
    sc.sane = !grown_past_limit;
    sc.at_density = l.edges > 0 && l.mean >= options_.emin && l.mean <= options_.emax;
    sc.fraction = l.edges ? double(l.bad()) / double(l.edges) : 0.0;
    sc.bad = l.bad();
    return sc;
  }

  /// The vertex count of the densest mesh the interval allows on the input's area (equilateral triangles of
  /// side emin: A / (sqrt(3)/2 emin^2) vertices), or of the input itself if that is denser (the first
  /// iterations only coarsen it).
  [[nodiscard]] double densest_vertex_count() const {
    const double densest = surface_area(work_) / (std::sqrt(3.0) / 2 * options_.emin * options_.emin);
    return std::max(densest, double(work_.num_vertices()));
  }

  /// `factor` times `densest` (densest_vertex_count()), saturated: the divergence limit
  /// (RemeshOptions::divergence_factor) and the automatic vertex budget (vertex_budget_factor).
  [[nodiscard]] static std::size_t vertex_count_limit(double factor, double densest) {
    const double limit = factor * densest;
    return limit >= 1e18 ? std::numeric_limits<std::size_t>::max() : std::size_t(limit);
  }

  IterationRecord iterate(int i) {
    IterationRecord rec;
    rec.iteration = i;
    const auto t_iter = Clock::now();

    auto t = Clock::now();
    if (replaces_reference(i)) {                                     // counted as projection time
      if (work_.has_garbage()) remap_hints(work_.compact().vertex);  // reference faces must be work_'s faces
      reference_.reset();                                            // free the old index before building the new one
      if (!options_.keep_input && !input_needed_later() && !recompute_best_) input_snapshot_ = MeshSnapshot();
      // When the last iteration was the best, its snapshot is work_ as it is now: the new reference shares
      // it rather than holding a second copy beside it.
      if (best_taken_after_ == i - 1 && !best_.empty())
        reference_ = std::make_shared<ReferenceSurface>(work_, best_);
      else
        reference_ = std::make_shared<ReferenceSurface>(work_);
      reset_hints();
      rec.times.projection += seconds_since(t);
      t = Clock::now();
    }
    // The previous iteration's record measured this mesh's edges (the reference rebuild above may have
    // compacted it, which only reorders them): its mean spares the pass measuring them again.
    const double mean_hint = recorded_iteration_ == i - 1 ? recorded_mean_ : -1;
    const StellarPassStats st =
        stellar_operations(work_, options_.emin, options_.emax, options_.stellar, options_.boundary, mean_hint);
    tidy_after_stellar(st.splits);
    rec.eimin = st.eimin;
    rec.eimax = st.eimax;
    rec.splits = st.splits;
    rec.collapses = st.collapses;
    rec.times.stellar = seconds_since(t);
    check_valid("stellar operations", i);
    report(Stage::kStellar, i, 0);

    t = Clock::now();
    rec.flips = correct_valence(work_, valence_options()).flips;
    rec.times.valence = seconds_since(t);
    check_valid("valence correction", i);
    report(Stage::kValence, i, 0);

    t = Clock::now();
    const bool guard_moves = guarding();
    const bool guard_folds = options_.fold_guard_angle < 180;
    if (guard_moves || guard_folds) {
      before_smoothing_.assign(work_.positions().begin(), work_.positions().end());
      hints_before_smoothing_ = hints_;
    }
    if (options_.smoothing.smoother == Smoother::kExplicit) {
      SmoothingOptions smoothing = options_.smoothing;
      smoothing.one_ring_next_to_locked_boundary = options_.boundary == BoundaryMode::kFixed;
      tangential_smoothing(work_, options_.rings, smoothing, smoothing_scratch_);
    } else {
      linear_smoothing(work_, options_.rings, options_.smoothing, smoothing_scratch_);
    }
    rec.times.smoothing = seconds_since(t);
    report(Stage::kSmoothing, i, 0);

    const auto t_projection = Clock::now();
    // The normals of the last smoothing sweep: the displacements were tangential, so they are still close,
    // and projection only uses them to detect back-facing sheets.
    if (options_.smoothing.sweeps == 0)
      compute_vertex_normals(work_, options_.smoothing.normals, smoothing_scratch_.normals);
    project_to_reference(work_, *reference_, smoothing_scratch_.normals, options_.projection, options_.boundary,
                         options_.emax, &hints_);
    rec.times.projection += seconds_since(t_projection);
    // Released, not kept for the next iteration: its arrays (adjacency rows, normals, next positions:
    // about 45 bytes per face) would otherwise sit beside the stellar pass and the Morton reorder, where
    // the peak memory of an iteration is. Reallocating them costs the page faults of those bytes each
    // iteration, which is small next to the iteration (bench/README.md, "Where the time goes").
    smoothing_scratch_ = SmoothingScratch();
    if (guard_folds)
      rec.unfolded_moves =
          undo_folding_moves(work_, before_smoothing_, options_.fold_guard_angle, kMaxUndoRounds, [&](std::uint32_t v) {
            if (v < hints_.size() && v < hints_before_smoothing_.size()) hints_[v] = hints_before_smoothing_[v];
          });
    if (guard_moves) rec.reverted_moves = undo_crossing_moves();
    if (guard_moves || guard_folds) {
      before_smoothing_ = {};
      hints_before_smoothing_ = {};
    }

    rec.vertices = work_.num_vertices();
    rec.faces = work_.num_faces();
    rec.lengths = edge_length_stats(work_, options_.emin, options_.emax);
    recorded_iteration_ = i;
    recorded_mean_ = rec.lengths.mean;
    rec.seconds = seconds_since(t_iter);
    return rec;
  }

  /// Whether the iterations in `log`, the last one at the interval's density and the best so far, are still
  /// refining the mesh: the last leaves a quarter or more of its edges outside, or a tenth or more with at
  /// least 10 % fewer bad edges than the one kExtraWindow iterations before it (about 2 % per iteration; a
  /// converged run gains less than 1 % per iteration and wanders by a few edges: the cheese at L = 0.5 %
  /// went from 36,812 to 32,817 between iterations 63 and 90). Under a tenth the post-processing is quick,
  /// however fast the iterations still gain (igea at [0.8, 1.2] mean edges: 2 % outside at iteration 10,
  /// gaining 8 % per iteration; a scaling study's `-n 10` stays 10). A mesh whose mean edge is not yet inside
  /// the interval is refining by definition (while all its edges are outside, each iteration has more of
  /// them: the earlier one scores as well). RemeshOptions::max_extra_iterations.
  [[nodiscard]] static bool still_refining(const std::vector<IterationRecord>& log) {
    const EdgeLengthStats& now = log.back().lengths;
    const std::size_t edges = std::max<std::size_t>(1, now.edges);
    if (4 * now.bad() >= edges) return true;
    if (10 * now.bad() < edges || log.size() <= std::size_t(kExtraWindow)) return false;
    return 10 * now.bad() <= 9 * log[log.size() - 1 - kExtraWindow].lengths.bad();
  }

  /// Whether this iteration's moves are checked for crossings: the input has thin parts and is still the
  /// projection target (thin_ describes its faces, which the hints name).
  [[nodiscard]] bool guarding() const { return !thin_.opposite_distance.empty() && !input_replaced(); }

  /// Whether vertex v lies on a thin part of the input (by its hint, before or after the smoothing).
  [[nodiscard]] bool on_thin_part(std::uint32_t v) const {
    return (v < hints_.size() && thin_.within(hints_[v], guard_reach_)) ||
           (v < hints_before_smoothing_.size() && thin_.within(hints_before_smoothing_[v], guard_reach_));
  }

  /// Undoes the smoothing and projection moves that put a face through another face on the thin parts of
  /// the input: among the faces with a vertex there, every pair that intersects now but did not before the
  /// smoothing gets the moved corners of both faces back where they were, until no such pair is left
  /// (the state before the smoothing is the fixed point). Returns the vertices moved back. Deterministic:
  /// each round works on the set of pairs the exact test gives.
  std::size_t undo_crossing_moves() {
    std::vector<Triangle> tris;
    std::vector<FaceId> ids;
    for (std::uint32_t fi = 0; fi < work_.face_capacity(); ++fi) {
      const FaceId f(fi);
      if (work_.is_deleted(f)) continue;
      Triangle t;
      bool thin = false;
      for (int k = 0; k < 3; ++k) {
        t[k] = work_.face_vertex(f, k).idx();
        thin = thin || on_thin_part(t[k]);
      }
      if (!thin) continue;
      tris.push_back(t);
      ids.push_back(f);
    }
    if (tris.empty()) return 0;
    std::size_t undone = 0;
    for (int round = 0; round < kMaxUndoRounds; ++round) {
      const SelfIntersections now = find_self_intersections(work_.positions(), tris);
      std::vector<std::uint32_t> back;
      for (const FacePair& pair : now.pairs) {
        if (is_listed_pair(before_smoothing_, tris[pair.first.idx()], tris[pair.second.idx()],
                           pair.first == pair.second))
          continue;
        for (const FaceId f : {pair.first, pair.second})
          for (const std::uint32_t v : tris[f.idx()])
            if (work_.positions()[v] != before_smoothing_[v]) back.push_back(v);
      }
      if (back.empty()) break;
      std::sort(back.begin(), back.end());
      back.erase(std::unique(back.begin(), back.end()), back.end());
      for (const std::uint32_t v : back) {
        work_.positions()[v] = before_smoothing_[v];
        if (v < hints_.size() && v < hints_before_smoothing_.size()) hints_[v] = hints_before_smoothing_[v];
      }
      undone += back.size();
    }
    return undone;
  }

  /// RemeshOptions::features with the interval's defaults filled in.
  /// RemeshStats::feature_fidelity: the output's feature edges against the input's (as marked at the start).
  void measure_feature_fidelity() {
    RemeshStats::FeatureFidelity& f = result_.stats.feature_fidelity;
    const Mesh& out = result_.mesh;
    const std::vector<Segment> segments = feature_segments(out);
    f.tolerance = 0.05 * 0.5 * (options_.emin + options_.emax);
    for (const Segment& s : segments) {
      const double len = (out.position(VertexId(s[1])) - out.position(VertexId(s[0]))).norm();
      f.edges_outside += len < options_.emin || len > options_.emax;
    }
    if (segments.empty() && input_feature_points_.empty()) return;
    std::vector<Segment> input_segments(input_feature_points_.size() / 2);
    for (std::uint32_t i = 0; i < input_segments.size(); ++i) input_segments[i] = {2 * i, 2 * i + 1};
    const CurveDistance d = curve_distance({out.positions(), segments}, {input_feature_points_, input_segments},
                                           options_.emin / 4, f.tolerance);
    f.output_to_input_max = d.a_to_b.max;
    f.output_to_input_mean = d.a_to_b.mean;
    f.output_length = d.a_to_b.length;
    f.input_to_output_max = d.b_to_a.max;
    f.input_to_output_mean = d.b_to_a.mean;
    f.input_length = d.b_to_a.length;
    f.covered = d.b_to_a.covered;
  }

  [[nodiscard]] FeatureOptions feature_options() const {
    FeatureOptions f = options_.features;
    if (f.min_curve_length < 0) f.min_curve_length = 10 * options_.emax;
    if (f.min_corner_spacing < 0) f.min_corner_spacing = 2 * options_.emin;
    if (f.min_loop_length < 0) f.min_loop_length = 3 * options_.emin;
    if (f.min_wedge_angle < 0)
      f.min_wedge_angle = 2 * std::asin(options_.emin / (2 * options_.emax)) * 180 / std::numbers::pi;
    if (f.wedge_clearance < 0) f.wedge_clearance = 2 * options_.emax;
    if (f.join_length < 0) f.join_length = 2 * options_.emin;
    if (f.tip_radius < 0) f.tip_radius = 0.5 * options_.emin;
    if (f.tip_crease_length < 0) f.tip_crease_length = 20 * options_.emax;
    return f;
  }

  /// The band inset of the enforcement's second run (fraction of emax - emin on each side).
  static constexpr double kNarrowMargin = 0.01;
  /// Adds a later enforcement run's work to the stage's totals (rounds, moves, flips, collapses, splits, curve
  /// recounts; the counts before and after stay the first run's and the caller's).
  static void add_enforce(EnforceStats& total, const EnforceStats& s) {
    total.rounds += s.rounds;
    total.moves += s.moves;
    total.flips += s.flips;
    total.collapses += s.collapses;
    total.splits += s.splits;
    total.curve_recounts += s.curve_recounts;
    total.crossing_refusals += s.crossing_refusals;
    total.unguarded_taken_back += s.unguarded_taken_back;
  }

  static bool lexicographic_less(const Vec3& a, const Vec3& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }
  /// Locks the vertices at the input's corners (boundary corners, RemeshOptions::boundary_corner_angle;
  /// feature corners; cone tips, which lie on no curve). Locked
  /// vertices never move, so a corner is found again by its exact position in a restored snapshot, which
  /// keeps no flags.
  void lock_corners(Mesh& mesh) const { set_corner_locks(mesh, true); }
  /// Clears those locks again (the caller gets back only the locks it set).
  void unlock_corners(Mesh& mesh) const { set_corner_locks(mesh, false); }
  void set_corner_locks(Mesh& mesh, bool locked) const {
    if (corner_positions_.empty()) return;
    parallel_for(
        std::uint32_t(0), mesh.vertex_capacity(),
        [&](std::uint32_t vi) {
          const VertexId v(vi);
          if (mesh.is_deleted(v) || mesh.is_isolated(v)) return;
          if (!std::binary_search(corner_positions_.begin(), corner_positions_.end(), mesh.position(v),
                                  lexicographic_less))
            return;
          const std::uint8_t f = mesh.vertex_flags(v);
          mesh.set_vertex_flags(v, std::uint8_t(locked ? f | kVertexLocked : f & ~kVertexLocked));
        },
        8192);
  }

  /// The iterations' valence options: with a fixed boundary, its vertices aim at their angle's valence.
  [[nodiscard]] ValenceOptions valence_options() const {
    ValenceOptions v = options_.valence;
    v.fixed_boundary_by_angle = options_.boundary == BoundaryMode::kFixed;
    return v;
  }

  /// A fixed boundary stays exactly where it is in every stage: its vertices are locked.
  void lock_fixed_boundary(Mesh& mesh) const {
    if (options_.boundary != BoundaryMode::kFixed) return;
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
      if (!mesh.is_deleted(VertexId(v)) && mesh.is_boundary(VertexId(v)))
        mesh.set_vertex_flags(VertexId(v), std::uint8_t(mesh.vertex_flags(VertexId(v)) | kVertexLocked));
  }

  /// After the reference was built from work_ (compacted, so reference faces are work_'s faces): each
  /// vertex's hint is a face around it; with a reference of its own, the reference face closest to it.
  void reset_hints() {
    hints_.assign(work_.vertex_capacity(), FaceId());
    parallel_for(
        std::uint32_t(0), work_.vertex_capacity(),
        [&](std::uint32_t v) {
          if (work_.is_deleted(VertexId(v)) || work_.is_isolated(VertexId(v))) return;
          // A reference of its own has other faces: its closest one, found once.
          hints_[v] = options_.reference ? reference_->triangles().closest_point(work_.position(VertexId(v))).face
                                         : Mesh::face(work_.halfedge(VertexId(v)));
        },
        8192);
  }

  /// After the stellar operations and the reordering: carry the hints to the new vertex ids; a vertex made
  /// by a split takes the hint of a neighbour (the faces of the reference did not change).
  void remap_hints(const std::vector<std::uint32_t>& old_to_new) {
    std::vector<FaceId> next(work_.vertex_capacity(), FaceId());
    for (std::uint32_t old = 0; old < old_to_new.size() && old < hints_.size(); ++old)
      if (old_to_new[old] != kInvalidIndex) next[old_to_new[old]] = hints_[old];
    hints_.swap(next);
    fill_missing_hints();
  }

  /// New elements go to the end of the arrays and deleted ones stay as tombstones. Every stage copes with
  /// both, but locality and memory suffer: once splits have added 5 % new vertices the mesh is renumbered
  /// in Morton order (which also compacts), and once 2 % of the vertex slots are dead it is compacted.
  void tidy_after_stellar(std::size_t splits) {
    new_since_reorder_ += splits;
    if (new_since_reorder_ > work_.num_vertices() / 20) {
      remap_hints(reorder_morton(work_));
      new_since_reorder_ = 0;
    } else if (work_.vertex_capacity() - work_.num_vertices() > work_.vertex_capacity() / 50) {
      remap_hints(work_.compact().vertex);
    } else {
      fill_missing_hints();
    }
  }

  /// A live vertex without a hint (made by a split) takes that of its first neighbour (in rotation order)
  /// that has one from before the pass; hints filled here are not read by their neighbours. Alone when the
  /// ids did not change (the common case once the mesh has settled): no per-vertex copies.
  void fill_missing_hints() {
    hints_.resize(work_.vertex_capacity(), FaceId());
    const std::vector<std::uint32_t> missing =
        parallel_filter(std::uint32_t(0), work_.vertex_capacity(),
                        [&](std::uint32_t v) { return !hints_[v].valid() && !work_.is_deleted(VertexId(v)); });
    std::vector<FaceId> found(missing.size(), FaceId());
    parallel_for(
        std::size_t(0), missing.size(),
        [&](std::size_t k) {
          work_.for_each_neighbor(VertexId(missing[k]), [&](VertexId u) {
            if (!hints_[u.idx()].valid()) return true;
            found[k] = hints_[u.idx()];
            return false;
          });
        },
        1024);
    for (std::size_t k = 0; k < missing.size(); ++k) hints_[missing[k]] = found[k];
  }

  void add_stage_times(const IterationRecord& rec) {
    StageTimes& t = result_.stats.times;
    t.stellar += rec.times.stellar;
    t.valence += rec.times.valence;
    t.smoothing += rec.times.smoothing;
    t.projection += rec.times.projection;
  }

  /// BestMesh::kRecompute: runs iterations 1..best again from the input, so that work_ becomes the best
  /// iteration's mesh. Every stage is deterministic, so this is the same mesh, bit for bit; its bad-edge
  /// count is checked against the first run's.
  void replay(int best, std::size_t best_bad) {
    RemeshStats& stats = result_.stats;
    reference_.reset();
    work_ = Mesh();
    if (input_) {
      work_ = marked_input();
      lock_corners(work_);
      lock_fixed_boundary(work_);
      reference_ = own_reference_ ? own_reference_ : std::make_shared<ReferenceSurface>(work_);
    } else {
      work_ = input_snapshot_.restore();
      lock_corners(work_);
      lock_fixed_boundary(work_);
      for (std::uint32_t v = 0; v < work_.vertex_capacity(); ++v)
        work_.set_halfedge(VertexId(v), HalfedgeId(input_vertex_halfedges_[v]));
      reference_ = own_reference_ ? own_reference_ : std::make_shared<ReferenceSurface>(work_, input_snapshot_);
    }
    reset_hints();
    new_since_reorder_ = 0;
    best_taken_after_ = -1;
    for (int i = 1; i <= best; ++i) {
      const IterationRecord rec = iterate(i);
      add_stage_times(rec);
      ++stats.replayed_iterations;
      report(Stage::kIteration, i, rec.lengths.bad(), /*in_progress=*/true);
    }
    EVENMESH_CHECK(edge_length_stats(work_, options_.emin, options_.emax).bad() == best_bad,
                   "replaying the iterations up to the best one did not give the same mesh");
    if (input_replaced()) reference_.reset();
    // What the snapshot mode post-processes is the restored snapshot: compacted, and with the outgoing
    // halfedges the build chooses. The same here, so that both modes give the same output file.
    const MeshSnapshot best_mesh(work_);
    work_ = Mesh();
    work_ = best_mesh.restore();
    lock_corners(work_);
  }

  /// A copy of the borrowed input, compacted, with its features marked as run() marked them on work_
  /// (deterministic), so that its curves are the ones the run keeps.
  [[nodiscard]] Mesh marked_input() const {
    Mesh mesh = *input_;
    apply_user_features(mesh, options_.features);
    if (mesh.has_garbage()) mesh.compact();
    mark_features(mesh, feature_options());
    return mesh;
  }

  /// The input surface, for the enforcement. While the reference has never been replaced it is the input;
  /// otherwise the input's index is rebuilt here, once, rather than kept through all iterations.
  const ReferenceSurface& input_reference() {
    if (own_reference_) return *own_reference_;
    if (!input_replaced()) return *reference_;
    if (!input_reference_) {
      reference_.reset();
      if (input_) {
        input_reference_ = std::make_unique<ReferenceSurface>(marked_input());
      } else {
        // Positions and triangles stay shared; the twins come from the soup, without a mesh.
        input_reference_ = std::make_unique<ReferenceSurface>(
            input_snapshot_, std::make_shared<const std::vector<std::uint32_t>>(soup_twins(*input_snapshot_.soup())));
        if (!options_.keep_input) input_snapshot_ = MeshSnapshot();
      }
    }
    return *input_reference_;
  }

  /// Whether the reference stops being the input surface during the run (it is replaced every p iterations).
  [[nodiscard]] bool input_replaced() const {
    return backoff_after_ > 0 || (options_.relax_period > 0 && options_.iterations >= options_.relax_period);
  }
  /// Whether the iterations relax (a reference other than the input), by -p or after a back-off.
  [[nodiscard]] bool relaxing() const { return options_.relax_period > 0 || backoff_after_ > 0; }
  /// Whether iteration i starts by replacing the reference with the current mesh.
  [[nodiscard]] bool replaces_reference(int i) const {
    if (options_.relax_period > 0) return i % options_.relax_period == 0;
    return backoff_after_ > 0 && i > backoff_after_ && (i - backoff_after_ - 1) % kBackOffPeriod == 0;
  }
  /// The iterations have stopped improving while many edges are still outside: at least kStagnantFraction
  /// of the best mesh's edges, kStagnantIterations after it. Healthy runs on the shared models are well under
  /// that fraction by iteration 10, and a crease-dominated solid that does not settle stays far above it
  /// (bench/README.md, "Why the defaults are what they are").
  [[nodiscard]] static bool stagnant(int i, int best_iteration, const BestScore& best) {
    constexpr double kStagnantFraction = 0.15;
    constexpr int kStagnantIterations = 5;
    return i >= 10 && best.fraction > kStagnantFraction && i - best_iteration >= kStagnantIterations;
  }
  /// Whether the post-processing will need the input surface after the reference has been replaced.
  [[nodiscard]] bool input_needed_later() const {
    return input_replaced() &&
           (options_.enforce.enabled || (options_.postprocess.enabled && options_.postprocess.reproject));
  }

  void check_valid(const char* stage, int iteration) const {
    if (!options_.validate_each_iteration) return;
    const ValidationReport r = validate(work_);
    EVENMESH_CHECK(r.ok(), std::string("mesh invalid after ") + stage + " in iteration " + std::to_string(iteration) +
                               ":\n" + r.to_string());
  }

  /// Throws BudgetExceeded when the mesh reports describe, or the process, is past its budget.
  void check_budgets(Stage stage, int iteration) const {
    const std::size_t vertices = current_->num_vertices();
    if (vertex_budget_ > 0 && vertices > vertex_budget_)
      throw BudgetExceeded(BudgetExceeded::Kind::kVertices, std::string(stage_name(stage)), iteration, vertices,
                           vertex_budget_);
    if (options_.max_memory_bytes > 0) {
      const std::size_t resident = resident_bytes();
      if (resident > options_.max_memory_bytes)
        throw BudgetExceeded(BudgetExceeded::Kind::kMemory, std::string(stage_name(stage)), iteration, resident,
                             options_.max_memory_bytes);
    }
  }

  /// Every stage boundary and heartbeat: checks the budgets (RemeshOptions::max_vertices, max_memory_bytes),
  /// then tells the progress callback, which may cancel.
  void report(Stage stage, int iteration, std::size_t bad, bool in_progress = false, int round = 0) {
    check_budgets(stage, iteration);
    if (!progress_) return;
    ProgressEvent e;
    e.stage = stage;
    e.in_progress = in_progress;
    e.round = round;
    e.backed_off = backoff_after_ > 0;
    e.iteration = iteration;
    e.iterations = std::max(options_.iterations, planned_iterations_);
    e.vertices = current_->num_vertices();
    e.bad_edges = bad;
    const double n = std::max(1, std::max(options_.iterations, planned_iterations_));
    // The iterations take the first 95 %; the stages after them (iteration 0) sit at 95 % until done.
    const bool after_iterations = stage == Stage::kPostConstrained || stage == Stage::kEnforce ||
                                  stage == Stage::kPostFree || stage == Stage::kFit;
    e.fraction = stage == Stage::kDone ? 1.0 : after_iterations ? 0.95 : std::min(0.95, 0.95 * iteration / n);
    if (!progress_(e)) throw Cancelled();
  }

  static void accumulate(PostProcessStats& total, const PostProcessStats& s) {
    if (total.listed_edges == 0 && total.solved_regions == 0) total.bad_before = s.bad_before;
    total.listed_edges += s.listed_edges;
    total.solved_regions += s.solved_regions;
    total.cg_iterations += s.cg_iterations;
    total.crossing_reverts += s.crossing_reverts;
    total.bad_after = s.bad_after;
  }

  const RemeshOptions& options_;
  const ProgressCallback& progress_;
  const Mesh* input_ = nullptr;             // the caller's input, when borrowed
  std::vector<Vec3> input_feature_points_;  // the input's feature edges, two points each (feature_fidelity)
  MeshSnapshot input_snapshot_;  // the input, when it was taken over, while needed (shared with the first reference)
  Mesh work_;
  MeshSnapshot best_;              // the best iteration's mesh while it is not work_ (docs/method.md §2.6)
  int best_taken_after_ = -1;      // the iteration after which best_ was taken (0: the input)
  const Mesh* current_ = &work_;   // the mesh progress reports describe
  std::size_t vertex_budget_ = 0;  // 0 until the setup has computed it
  std::shared_ptr<ReferenceSurface> reference_;        // projection target, replaced every p iterations
  std::shared_ptr<ReferenceSurface> own_reference_;  // of RemeshOptions::reference (null without one)
  std::unique_ptr<ReferenceSurface> input_reference_;  // the input surface, built when the enforcement needs it
  SmoothingScratch smoothing_scratch_;
  std::vector<FaceId> hints_;    // per vertex of work_: the reference face it was last projected onto
  bool recompute_best_ = false;  // BestMesh resolved for this input
  std::vector<std::uint32_t> input_vertex_halfedges_;  // of the taken-over input, for replay()
  std::size_t new_since_reorder_ = 0;
  // The mean edge length the last iteration's record measured, and that iteration (0: none): valid for the
  // next iteration only, since each iteration's record ends it and nothing changes the edges in between.
  int recorded_iteration_ = 0;
  double recorded_mean_ = 0;
  std::vector<Vec3> corner_positions_;  // of the locked boundary corners, sorted (lexicographic_less)
  ThinParts thin_;                      // of the input; empty when the crossing guard has nothing to watch
  double guard_reach_ = 0;              // crossing_guard_reach·emax
  std::vector<Vec3> before_smoothing_;  // positions before this iteration's smoothing (guarded runs only)
  std::vector<FaceId> hints_before_smoothing_;
  static constexpr int kMaxUndoRounds = 16;
  int planned_iterations_ = 0;               // options_.iterations plus the extra ones decided so far
  int backoff_after_ = 0;                    // the iteration after which the run relaxes because it diverged (0: never)
  static constexpr int kBackOffPeriod = 10;  // the relaxation period after a back-off (the paper's p)
  static constexpr int kExtraWindow = 5;     // iterations over which still_refining() measures the gain
  RemeshResult result_;
};

}  // namespace

RemeshResult remesh(const Mesh& input, const RemeshOptions& options, const ProgressCallback& progress) {
  check_options(options);
  return run_with_threads(options.threads, [&] { return Remesher(input, options, progress).run(); });
}

RemeshResult remesh(Mesh&& input, const RemeshOptions& options, const ProgressCallback& progress) {
  check_options(options);
  return run_with_threads(options.threads, [&] { return Remesher(std::move(input), options, progress).run(); });
}

}  // namespace evenmesh
