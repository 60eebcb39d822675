#pragma once
// Options of the interval remesher (docs/method.md); what a run returns is engine/remesh/results.h. Every
// field gives its meaning, unit and default; "[A<n>]" names the entry of the ambiguity register
// (docs/method.md §6) that the default resolves, and the listed alternatives are the enum values.

#include "engine/mesh/mesh.h"
#include "engine/mesh/snapshot.h"
#include "engine/geometry/normals.h"
#include "engine/smooth/smoothing_options.h"
#include "engine/stats/edge_stats.h"
#include "engine/remesh/enforce_options.h"
#include "engine/remesh/features.h"
#include "engine/remesh/fit.h"
#include "engine/remesh/untangle.h"

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace evenmesh {

/// [A1] Order of the edge list of the stellar operations.
enum class EdgePriority {
  kRelativeDeviation,  ///< descending | |e| - c | / c, ties by edge index (default)
  kLongFirst,          ///< all long edges longest-first, then all short edges shortest-first
  kIndex,              ///< plain edge-index order (no priority; a baseline)
};

/// [A2] Vertices marked after a successful stellar operation.
///
/// The specification recommends marking every vertex whose star changed. evenmesh defaults to a mix measured
/// to be better for this method: a collapse marks the whole changed star (the survivor's 1-ring), a split only
/// its edge's endpoints and the new vertex, so the two vertices opposite the split edge stay available to the
/// rest of the pass. The mix leaves fewer edges outside the interval after the iterations than either
/// alternative, and marking endpoints only also costs more CPU time
/// (bench/README.md, "Why the defaults are what they are").
enum class MarkPolicy {
  kSplitEndpoints,  ///< a collapse marks its changed star, a split its endpoints and new vertex (default)
  kChangedStars,    ///< every vertex whose star changed (the specification's recommendation)
  kEndpoints,       ///< only the operated edge's endpoints (and the new vertex)
};

/// [A3] Length target c used in the placement energy.
enum class PlacementTarget {
  kIntermediate,  ///< c = min(2·mi, m), the intermediate interval's centre (default)
  kFinal,         ///< m = (emin + emax) / 2, the paper's formula read literally
};

/// [A4] How the new (split) or surviving (collapse) vertex is placed on the operated segment.
enum class PlacementSearch {
  kOptimal,   ///< minimise sum (|P(t) - Vj| - c)^2: 11 samples, then golden section to 1e-6 (default)
  kMidpoint,  ///< t = 1/2
};

/// [A7] Valence deviation measured by the flips.
///
/// The specification recommends the squared form; evenmesh defaults to the absolute form because it was
/// measured to be far better for this method: the squared form leaves many times more edges outside the
/// interval after the iterations, and a lower valence-6 share
/// (bench/README.md, "Why the defaults are what they are"). It flips pairs of valence-8 vertices into four
/// valence-7 ones (8,8,6,6 -> 7,7,7,7), which the absolute form leaves, and those extra flips keep the
/// stellar operations busy undoing them.
enum class ValenceRule {
  kAbsolute,  ///< sum |val - opt| (default)
  kSquared,   ///< sum (val - opt)^2 (pmp-library; the specification's recommendation)
};

/// [A11] Projection onto the reference surface.
enum class ProjectionMode {
  kClosestPoint,  ///< closest point among the faces facing the vertex normal's way (default)
  kNormalRay,     ///< ray along the vertex normal (both directions, nearer hit); closest point if none
};

/// [A6]/[A12] Treatment of boundary vertices.
enum class BoundaryMode {
  kResample,  ///< boundary edges are split and collapsed along the boundary; boundary vertices are projected
              ///< onto the reference boundary polyline and never smoothed (default)
  kFixed,     ///< boundary edges and vertices are never touched (no split, collapse or projection)
};

/// [A13] The saved mesh before the first iteration.
enum class InitialBest {
  kNone,   ///< none: the output always comes from an iteration (default)
  kInput,  ///< the input mesh counts as a candidate
};

/// How the remesher keeps the best iteration's mesh (docs/method.md §2.6) until the post-processing.
enum class BestMesh {
  kAuto,       ///< kRecompute for inputs of at least 1M faces, else kSnapshot (default)
  kSnapshot,   ///< a compact copy of the mesh after each improving iteration (about 28 bytes per face,
               ///< held through the next iterations, where the peak memory is)
  kRecompute,  ///< only the iteration's number: when a later iteration was worse, the iterations up to the
               ///< best are run again from the input (they are deterministic: the same mesh, bit for bit).
               ///< No copy at all; costs up to n more iterations, but only when the best was not the last
               ///< (on the large scans of bench/README.md, "Large models", it always was)
};

/// [A14] Mesh the post-processing runs on.
enum class PostProcessTarget {
  kBest,  ///< the saved best mesh (default; the paper's text)
  kLast,  ///< the mesh after the last iteration (the paper's pseudo-code)
};

/// [A15] Region S of the post-processing energy around an edge.
enum class EdgeStarMode {
  kIteratedStar,      ///< S4(e): distance <= 3 from the edge's faces' vertices (default)
  kEndpointDistance,  ///< distance <= 4 from the edge's endpoints
};

/// [A16] Neighbourhood counted by the post-processing priority.
enum class PostPriority {
  kTouching,  ///< bad edges with at least one endpoint in S4(e) (default)
  kInside,    ///< bad edges with both endpoints in S4(e)
};

/// [A17] Non-linear conjugate-gradient update.
enum class CgVariant {
  kPolakRibierePlus,  ///< PR+ with restarts (default)
  kFletcherReeves,
};

struct StellarOptions {
  EdgePriority priority = EdgePriority::kRelativeDeviation;
  MarkPolicy marking = MarkPolicy::kSplitEndpoints;
  PlacementTarget placement_target = PlacementTarget::kIntermediate;
  PlacementSearch placement = PlacementSearch::kOptimal;
  /// [A5] Reject collapses whose surviving faces would flip or degenerate (area < 1e-12·c²). Default on.
  bool collapse_geometric_guard = true;
  /// With the geometric guard: no collapse turns a surviving face by more than this many degrees (the fold
  /// guard of docs/method.md, "Fidelity to the input"; 180: off).
  double collapse_max_turn_deg = 60;
  /// [A5] Botsch–Kobbelt guard: reject a collapse that creates an edge longer than eimax. Default off.
  bool collapse_long_edge_guard = false;
};

struct ValenceOptions {
  ValenceRule rule = ValenceRule::kAbsolute;
  int max_sweeps = 10;          ///< sweeps over all edges; stops early when a sweep flips nothing
  bool geometric_guard = true;  ///< new triangles non-degenerate and not folded over
  /// Fold guard (flip_adds_fold; docs/method.md, "Fidelity to the input"): no flip makes an edge of its
  /// quad turn by more than this many degrees where it turned by less. 180: off.
  double max_turn_deg = 60;
  /// Only flips whose new edge length lies in [min_new_length, max_new_length] (a flip changes no other
  /// length). Unbounded in the iterations; the final valence polish uses [emin, emax].
  double min_new_length = 0;
  double max_new_length = std::numeric_limits<double>::infinity();
  /// Feature vertices count their faces sector by sector (between consecutive curve edges), each against
  /// the round number of 60° angles it spans, instead of their valence against 6 (valence.cpp). Off by
  /// default: it raises the cheese's valence and halves its distance at 0.5 %, but leaves intersecting
  /// pairs where creases crowd (bench/README.md, "Crease sides and the free mode's bound").
  bool sector_targets = false;
  /// Locked boundary vertices (BoundaryMode::kFixed's seams; set by the remesher) aim at the valence their
  /// angle θ asks for, round(θ / 60°) + 1 (at least 2), instead of 4: a seam cut through a mesh turns
  /// anywhere from 60° to 300°, and aiming all of it at 4 flipped the faces beside it out of the interval.
  bool fixed_boundary_by_angle = false;
};

struct ProjectionOptions {
  ProjectionMode mode = ProjectionMode::kClosestPoint;
};

struct PostProcessOptions {
  bool enabled = true;
  PostProcessTarget target = PostProcessTarget::kBest;
  int constrained_passes = 1;  ///< tangent-plane passes (Eq. 2)
  /// Unconstrained passes of the paper's energy (they run only while edges are outside). Off by default:
  /// the interval enforcement's free mode fixes the same last edges with moves confined to them, while this
  /// pass moves whole regions off the input and costs distance to it
  /// (bench/README.md, "Why the defaults are what they are"). A run that backed off to relaxation
  /// (RemeshStats::relaxed_after_iteration) takes at least one, as the paper's relaxed runs do.
  int free_passes = 0;
  bool skip_good_edges = true;  ///< skip a listed edge that has become good by the time it is reached
  int star_rings = 4;           ///< the n of the n-th edge star S_n(e)
  EdgeStarMode star = EdgeStarMode::kIteratedStar;
  PostPriority priority = PostPriority::kTouching;
  CgVariant cg = CgVariant::kPolakRibierePlus;
  int max_cg_iterations = 200;
  /// A region's CG stops once its gradient norm is below this fraction of the starting one (relative, since
  /// E1 scales with length^4: an absolute threshold would depend on the units of the mesh).
  double cg_tolerance = 1e-10;
  bool reproject = false;  ///< [A18] project the vertices onto the input surface afterwards
  /// Keep a region's solution only if it leaves no more of the region's edges outside [emin, emax] than
  /// before (a guard; the paper keeps every solution). The L2 energy E1 can push edges that were inside the
  /// interval out of it, which the free pass otherwise does on a large scale.
  bool monotone = true;
  /// Keep a region's solution only if no face around its vertices turns over, and no edge at a moved
  /// vertex folds (its faces' normals more than 90 degrees apart, where they were not): the L2 energy only
  /// sees lengths, and on a flat part its optimum can push a vertex across a neighbour's edge. A run that
  /// backed off to relaxation post-processes without it, as the paper does: its mesh has folds already, and
  /// the guard then refuses most solutions and leaves edges outside the interval (bench/README.md,
  /// "Why the defaults are what they are").
  bool fold_guard = true;
  /// Listed edges whose regions are set up, coloured and solved together, in priority order. Only the
  /// memory depends on it (a region's sets take about a kilobyte); the result does not.
  std::size_t region_window = 16384;
  /// The edges left as they are, not listed (set by the remesher: EnforceOptions::scope).
  EdgeScope scope;
};

/// What a run does when its iterations diverge or stall on the input surface (RemeshOptions::divergence_factor
/// and the stall rule in remesh.cpp): the vertex count past the limit, or the bad edges no longer decreasing
/// while many remain.
enum class DivergenceAction {
  kRelax,  ///< go on with the paper's relaxation (p = 10) from the current mesh, and report it (default)
  kStop,   ///< stop at a runaway vertex count with the best mesh so far (a stall is left to run)
};

/// The most rings the k-ring filter (RemeshOptions::rings) and the edge stars of the post-processing
/// (PostProcessOptions::star_rings) accept. Their cost grows with the square of the rings (a k-ring holds about
/// 3k(k+1) vertices); 10 rings already cost about 25 times the default's 2, and a filter that wide averages
/// over a disc of 10 edges, more than any run of the method needs.
inline constexpr int kMaxRings = 10;

struct RemeshOptions {
  double emin = 0;       ///< shortest allowed edge length, absolute units (> 0)
  double emax = 0;       ///< longest allowed edge length, absolute units (> emin)
  int iterations = 100;  ///< n: outer iterations (>= 0)
  /// Iterations run past n while the mesh is still refining: when iteration n (or a later one) has its mean
  /// edge outside the interval, or is the best so far and leaves a quarter or more of its edges outside, or a
  /// tenth or more and 10 % fewer than five iterations before, one more runs, up to n plus this many (0:
  /// exactly n). The post-processing is made for the few bad edges a converged run leaves; on a mesh still
  /// far from the interval it refines one edge at a time (the cheese at L = 0.5 % with n = 3 had not finished
  /// after 75 minutes; bench/README.md, "Too few iterations"). Not with n = 0 (the input itself is
  /// post-processed) nor while relaxing (-p, or after a back-off).
  int max_extra_iterations = 50;
  int rings = 2;         ///< k: rings of the low-pass filter (1..kMaxRings)
  /// p: replace the projection reference by the current mesh every p iterations (0: never, the default: the
  /// output stays on the input surface). The paper's runs use p = 10 (its Table 1, bench/table1.py); that
  /// relaxation smooths the reference and costs fidelity (docs/method.md, "Fidelity").
  int relax_period = 0;
  /// The surface to stay on, when it is not the input itself: a piece of a larger mesh remeshed again (a
  /// distributed run's band, tools/mpi) stays on the original surface around it, not on its own earlier
  /// remesh. It should reach past the input by a few emax wherever the input has a boundary that is not
  /// the reference's. Its creases are detected as the input's are. Not with relax_period > 0.
  std::shared_ptr<const Mesh> reference;
  int threads = 0;  ///< worker threads (0: all cores). Scoped to the call (a task arena)
  BoundaryMode boundary = BoundaryMode::kResample;
  /// With kFixed: edges whose midpoint lies within this distance of a boundary vertex are left to a later
  /// run that remeshes that zone with the boundary free (a distributed run's bands, tools/mpi): the
  /// post-processing neither works on them nor counts them in o_cpp, o_enforce and o_final. Next to a
  /// frozen seam cut through fine input faces some edges cannot reach the interval, and the post-processing's
  /// retries for them cost most of a slab's time. 0: every edge but the boundary's own counts.
  double fixed_boundary_margin = 0;
  /// With kResample: boundary vertices where the loop turns by more than this many degrees are corners and
  /// stay where they are (locked), at most one per 2·emax of loop (engine/remesh/corners.h). 180: none.
  double boundary_corner_angle = 45;
  /// Sharp features kept as curves (engine/remesh/features.h): creases found by dihedral angle and edges
  /// marked kEdgeFeature on the input.
  FeatureOptions features;
  /// Where the input has another sheet facing against it within this many emax (a plate, a fin, a narrow
  /// gap: engine/remesh/thin_parts.h), each iteration's smoothing moves that put a face through another
  /// face are undone. 0, the default: no such check (measured in bench/README.md, "Fidelity": it did not
  /// lower the self-intersections of the output, which the post-processing creates).
  double crossing_guard_reach = 0;
  /// Fold guard (engine/remesh/fold_guard.h): each iteration's smoothing and projection moves that make two
  /// neighbouring faces turn by more than this many degrees, where they turned by less before, are undone.
  /// 180: off.
  double fold_guard_angle = 90;
  InitialBest initial_best = InitialBest::kNone;
  StellarOptions stellar;
  ValenceOptions valence;
  SmoothingOptions smoothing;
  ProjectionOptions projection;
  PostProcessOptions postprocess;
  EnforceOptions enforce;  ///< interval enforcement after the tangent pass (not in the paper; see enforce.h)
  /// The fit to the input after the post-processing (not in the paper; fit.h): vertices move a little off the
  /// input so that the output straddles it instead of lying under it. Off: every vertex stays on the input.
  FitOptions fit;
  UntangleOptions untangle;  ///< removal of self-intersections, the last stage (not in the paper; untangle.h)
  BestMesh best_mesh = BestMesh::kAuto;
  /// The iterations diverge when the vertex count exceeds this many times that of the densest mesh the
  /// interval allows on the input's area (equilateral triangles of side emin), or of the input if denser
  /// (a healthy run stays below 1); on_divergence says what happens then.
  double divergence_factor = 2;
  DivergenceAction on_divergence = DivergenceAction::kRelax;
  /// Budgets, the backstop behind the divergence rule above: a run whose working mesh holds more than
  /// max_vertices vertices, or whose process holds more than max_memory_bytes of resident memory, stops at
  /// the next stage boundary (every stage of every iteration, and the heartbeats inside the post-processing)
  /// and throws BudgetExceeded, returning nothing. max_vertices 0 (the default): vertex_budget_factor times
  /// the vertex count of the densest mesh the interval allows on the input's area, or of the input if that is
  /// denser (RemeshStats::vertex_budget). max_memory_bytes 0: no memory budget.
  std::size_t max_vertices = 0;
  double vertex_budget_factor = 8;
  std::size_t max_memory_bytes = 0;
  bool validate_each_iteration = false;  ///< run the invariant checker after every stage (slow; for debugging)
  /// Return a compact snapshot of the input in RemeshResult::input (for comparing the output with it after
  /// a remesh(Mesh&&) call, which does not leave the caller a copy).
  bool keep_input = false;
};

/// Throws InputError naming the first invalid field (emin <= 0, emax <= emin, NaN, k < 1, n < 0, ...).
void check_options(const RemeshOptions& options);

}  // namespace evenmesh
