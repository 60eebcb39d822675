#pragma once
// What a run of the remesher returns (engine/remesh/remesh.h): the output mesh and its statistics, per
// iteration and per stage. The options that produce them are engine/remesh/options.h.

#include "engine/remesh/options.h"

#include <cstddef>
#include <vector>

namespace evenmesh {

/// Wall-clock seconds spent per stage.
struct StageTimes {
  double setup = 0, stellar = 0, valence = 0, smoothing = 0, projection = 0, postprocess = 0, metrics = 0;
  [[nodiscard]] double total() const {
    return setup + stellar + valence + smoothing + projection + postprocess + metrics;
  }
};

/// One row of the per-iteration log (the data of the paper's Figures 1 and 2).
struct IterationRecord {
  int iteration = 0;
  std::size_t vertices = 0, faces = 0;
  EdgeLengthStats lengths;      ///< against the final interval
  double eimin = 0, eimax = 0;  ///< the intermediate interval used by the stellar operations
  std::size_t splits = 0, collapses = 0, flips = 0;
  std::size_t reverted_moves = 0;  ///< smoothing moves undone because they crossed another face (thin parts)
  std::size_t unfolded_moves = 0;  ///< smoothing and projection moves undone by the fold guard
  StageTimes times;
  double seconds = 0;  ///< wall time of the whole iteration
};

struct PostProcessStats {
  std::size_t listed_edges = 0;    ///< edges in the priority list
  std::size_t solved_regions = 0;  ///< regions actually minimised (not skipped)
  std::size_t cg_iterations = 0;
  std::size_t bad_before = 0, bad_after = 0;
  /// Vertices put back because the pass's moves left the surface crossing itself where it did not (the
  /// tangent pass, with the crossing guard: remesh()).
  std::size_t crossing_reverts = 0;
};

struct RemeshStats {
  double emin = 0, emax = 0;  ///< the absolute interval used
  std::vector<IterationRecord> log;
  int best_iteration = 0;  ///< iteration whose mesh was kept (0: the input, with InitialBest::kInput)
  /// The vertex count past which the run counts as diverging (see diverged_at_iteration).
  std::size_t vertex_limit = 0;
  std::size_t vertex_budget = 0;  ///< the vertex budget the run had (RemeshOptions::max_vertices)
  /// The iteration after which the vertex count exceeded vertex_limit (divergence_factor times the densest
  /// mesh the interval allows on the input's area): the iterations stopped there and the best mesh before it
  /// was kept. 0: none.
  int diverged_at_iteration = 0;
  /// Iterations run past RemeshOptions::iterations because the mesh was still refining
  /// (RemeshOptions::max_extra_iterations).
  int extra_iterations = 0;
  /// The iteration after which a run that diverged or stalled on the input went on relaxing (0: none), and why.
  int relaxed_after_iteration = 0;
  std::string relaxed_because;
  /// The input's thin parts (engine/remesh/thin_parts.h): faces with another sheet facing against them
  /// closer than emin (the output's edges cannot resolve the gap or thickness there), and their area.
  std::size_t thin_faces = 0;
  double thin_area = 0;
  /// Input faces with a facing sheet within RemeshOptions::crossing_guard_reach, where moves are checked.
  std::size_t guarded_faces = 0;
  /// The input's features (engine/remesh/features.h): feature edges (those detected among them), the
  /// vertices on their curves and the corners, which stay where they are.
  std::size_t feature_edges = 0, detected_feature_edges = 0, feature_curve_vertices = 0, feature_corners = 0;
  /// Sharp edges dropped with pieces shorter than FeatureOptions::min_curve_length, and corners left
  /// unlocked for being too close to another.
  std::size_t dropped_feature_edges = 0, merged_feature_corners = 0;
  std::size_t curve_fit_moves = 0;                 ///< crease vertices the curve fit moved (engine/remesh/projection.h)
  std::size_t rough_feature_edges = 0;             ///< detected sharp edges dropped with rough pieces (max_flank_angle)
  std::size_t opened_wedges = 0, wedge_edges = 0;  ///< narrow wedges opened and crease edges unmarked for them
  std::size_t cone_tips = 0;  ///< vertices kept in place as the tips of cones (FeatureOptions::tip_deficit_deg)
  std::size_t joined_feature_ends = 0;  ///< crease ends joined to a curve one edge away (FeatureOptions::join_angle)
  /// Feature loops shorter than 3·emin, which three edges of the interval cannot follow: not kept.
  std::size_t short_feature_loops = 0;
  /// Of the feature edges and corners, those the caller gave (FeatureOptions::edges and corners) that were
  /// not marked on the input already.
  std::size_t user_feature_edges = 0, user_corners = 0;
  /// How the output's feature curves match the input's (0 and 1 when there are none): the largest and mean
  /// distance from the output's feature edges to the input's and back (sampled every emin/4,
  /// engine/stats/curve_distance.h), the fraction of the input's feature length within 0.05·(emin+emax)/2
  /// of an output feature edge, and the output's feature edges outside [emin, emax].
  struct FeatureFidelity {
    double output_to_input_max = 0, output_to_input_mean = 0;
    double input_to_output_max = 0, input_to_output_mean = 0;
    double input_length = 0, output_length = 0;
    double covered = 1;
    double tolerance = 0;
    std::size_t edges_outside = 0;
  } feature_fidelity;
  int replayed_iterations = 0;  ///< iterations run again to recover the best mesh (BestMesh::kRecompute)
  std::size_t o_iter = 0;       ///< bad edges of the kept mesh, before post-processing
  std::size_t o_cpp = 0;        ///< after the constrained post-processing pass(es)
  std::size_t o_enforce = 0;    ///< after the interval enforcement (equals o_cpp when it is off)
  std::size_t o_final = 0;      ///< the output's bad-edge count (after the free pass(es), which run only
                                ///< while bad edges remain)
  // With BoundaryMode::kFixed the four counts leave out the frozen boundary's own edges, which no stage may
  // change, and those within RemeshOptions::fixed_boundary_margin of it.
  PostProcessStats constrained, free;
  EnforceStats enforce;
  FitStats fit;
  UntangleStats untangle;
  /// After the post-processing: vertices off the boundary (interior, or on a crease) moved back onto the
  /// input surface (the tangent pass moves them in their tangent planes, the free passes in 3-D), and those
  /// left off it because going all the way back would have put an edge outside the interval, folded a face or
  /// crossed one.
  std::size_t returned_to_surface = 0, off_surface_vertices = 0;
  std::size_t partly_returned_to_surface = 0;  ///< of the off-surface vertices, moved only part of the way back
  std::size_t returns_reverted = 0;  ///< returns put back by the whole-mesh crossing check (meshes with creases)
  /// The careful post-processing (crossings of the tangent pass put back, unguarded attempts that gained
  /// nothing taken back) left edges outside, and the plain one, run again from the same mesh, left fewer:
  /// its result was kept (remesh()).
  bool plain_post_process = false;
  StageTimes times;  ///< totals over the run
  /// The parts of times.postprocess: the tangent pass(es), the enforcement (both of its runs), the free
  /// pass(es) with the optional reprojection.
  struct PostProcessTimes {
    double tangent = 0, enforce = 0, free = 0, fit = 0, untangle = 0;
  } postprocess_times;
  int threads = 0;  ///< worker threads used
};

struct RemeshResult {
  Mesh mesh;  ///< the output, compacted (no deleted elements)
  RemeshStats stats;
  MeshSnapshot input;  ///< the input, compacted, when RemeshOptions::keep_input was set; else empty
};

}  // namespace evenmesh
