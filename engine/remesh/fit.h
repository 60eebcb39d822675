#pragma once
// The fit (docs/method.md, "Fitting the output to the input"): a remesh whose vertices all lie on the input
// surface is still a chord of it. Its triangles cut under every bend of the input, and most of all under
// the input's own edges when the input is coarser than the output. The fit moves the vertices a little
// off the surface so that the output's triangles straddle the input instead of lying under it.
//
// Each round samples both surfaces at a fixed density: the input's vertices, a lattice on each input face,
// and three points on each output face. Each sample is paired with its closest point on the other surface.
// The round then minimises, over the vertex displacements d_v, the sum over the pairs of the squared
// distance along the output face's normal (point-to-plane, as in ICP), plus stiffness·|d_v|² per vertex.
// Every sample on output face f sees the same normal n_f, so a face's samples fold into a 3×3 matrix and a
// 3-vector, and the system is solved by conjugate gradients with a 3×3 block preconditioner.
//
// The displacements are then made safe, in this order:
//   - each one is capped at max_move times the vertex's mean edge length;
//   - a vertex whose move takes one of its edges outside [emin, emax], turns one of its faces by more
//     than max_face_turn_deg, or folds an edge of its faces past 90° (as the fold guard of the iterations
//     counts it, engine/remesh/fold_guard.h) has it halved, and after eight halvings dropped.
// Vertices on a curve (boundary, feature), their neighbours on a feature, locked vertices and the ends of
// edges already outside the interval do not move.
//
// Parallel (closest points in batches, the solve per face and per vertex); deterministic for any thread
// count: samples are placed by rule, not at random, and every reduction has a fixed order.

#include "engine/core/progress.h"
#include "engine/mesh/mesh.h"

#include <cstddef>

namespace evenmesh {

class ReferenceSurface;  // engine/remesh/projection.h

struct FitOptions {
  bool enabled = true;
  int rounds = 2;                 ///< rounds; each pairs the samples again (>= 1)
  double samples_per_face = 3;    ///< input samples per output face's area, on top of the input's vertices (> 0)
  double stiffness = 0.1;         ///< weight of |d_v|², against a sample pair's squared distance (> 0)
  double max_move = 0.1;          ///< largest move per round, in units of the vertex's mean edge length (> 0)
  double max_face_turn_deg = 20;  ///< largest turn of a face's normal over the stage, in degrees (0, 90]
  int cg_iterations = 40;         ///< conjugate-gradient iterations per round (>= 1)
};

struct FitStats {
  int rounds = 0;
  std::size_t input_samples = 0;   ///< per round
  std::size_t output_samples = 0;  ///< per round
  std::size_t moved_vertices = 0;  ///< vertices that the stage left elsewhere than it found them
  std::size_t held_moves = 0;      ///< vertex moves cut short or dropped (interval, face turn, fold guard), all rounds
  /// Mean distance between the paired samples (both directions together) before the first round and
  /// before the last one: the stage's own measure of its progress, not an independent one.
  double sample_distance_before = 0, sample_distance_last = 0;
  double mean_move = 0, max_move = 0;  ///< distances the moved vertices went, over the stage
};

/// Fits `mesh` to `reference` (the input surface). Precondition: no deleted elements (compact first).
/// `checkpoint` (optional) runs between the rounds' steps: progress and cancellation.
FitStats fit_to_reference(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                          const FitOptions& options, const Checkpoint& checkpoint = {});

}  // namespace evenmesh
