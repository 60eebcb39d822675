#pragma once
// The fit (not in the paper): a remesh whose vertices all lie on the input surface is a chord of it, whose
// triangles cut under every bend of the input; the fit moves the vertices a little off the surface so that
// the output's triangles straddle the input instead.
// Design: docs/method.md, "Fitting the output to the input".

#include "engine/core/progress.h"
#include "engine/geometry/self_intersection.h"
#include "engine/mesh/mesh.h"

#include <cstddef>
#include <vector>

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
  /// Drop the moves of the vertices of faces that a round leaves crossing a face they did not cross
  /// before (a count of the whole mesh's self-intersections per check; see fit_to_reference).
  bool intersection_guard = true;
};

struct FitStats {
  int rounds = 0;
  std::size_t input_samples = 0;   ///< per round
  std::size_t output_samples = 0;  ///< per round
  std::size_t moved_vertices = 0;  ///< vertices that the stage left elsewhere than it found them
  std::size_t held_moves = 0;      ///< moves cut short or dropped (interval, face turn, fold, crossing), all rounds
  std::size_t crossing_drops = 0;  ///< vertex moves dropped because their faces crossed another face, all rounds
  /// Mean distance between the paired samples (both directions together) before the first round and
  /// before the last one: the stage's own measure of its progress, not an independent one.
  double sample_distance_before = 0, sample_distance_last = 0;
  double mean_move = 0, max_move = 0;  ///< distances the moved vertices went, over the stage
};

/// Fits `mesh` to `reference` (the input surface): each round samples both surfaces by rule, pairs each
/// sample with its closest point on the other surface and minimises the pairs' point-to-plane distances
/// plus stiffness·|d_v|² over the vertex displacements d_v (conjugate gradients, 3×3 block preconditioner).
/// The moves are then made safe: each is capped at max_move times the vertex's mean edge length, and a
/// move that takes one of its edges outside [emin, emax], turns one of its faces by more than
/// max_face_turn_deg, or folds an edge of its faces past 90° (as engine/remesh/fold_guard.h counts it) is
/// halved, and after eight halvings dropped. Vertices on a curve (boundary, feature), their neighbours on a
/// feature, locked vertices and the ends of edges already outside the interval do not move. With
/// options.intersection_guard, a round then counts the mesh's intersecting face pairs; the moved vertices
/// of a pair that was not there at the round's start go back, their neighbours' moves are made safe again
/// around them, and the count is repeated until no new pair is left (so the stage never adds a
/// self-intersection; each repetition drops at least one move). Parallel; deterministic for any thread
/// count. Precondition: no deleted elements (compact first).
/// `checkpoint` (optional) runs between the rounds' steps: progress and cancellation. With the guard on,
/// `crossings` (optional) receives the intersecting pairs of the mesh as the stage leaves it, as
/// find_self_intersections() lists them (the untangling starts from them instead of counting again).
FitStats fit_to_reference(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                          const FitOptions& options, const Checkpoint& checkpoint = {},
                          std::vector<FacePair>* crossings = nullptr);

}  // namespace evenmesh
