#pragma once
// Options of the low-pass filter (engine/smooth/tangential.h, engine/smooth/linear.h), part of RemeshOptions.

#include "engine/geometry/normals.h"

namespace evenmesh {

/// How the low-pass filter computes the displacements (issue: the explicit filter against the linear system).
enum class Smoother {
  kExplicit,       ///< the paper's explicit k-ring filter (default)
  kLinearLdlt,     ///< the linear-system baseline of docs/method.md §2.3, Eigen SimplicialLDLT
  kLinearCg,       ///< the same system, Eigen ConjugateGradient
  kLinearCholmod,  ///< the same system, CHOLMOD supernodal LLT (when the build has SuiteSparse)
};

struct SmoothingOptions {
  Smoother smoother = Smoother::kExplicit;
  int sweeps = 1;       ///< [A9] Jacobi sweeps per outer iteration
  double lambda = 1.0;  ///< [A9] step towards the weighted centroid (1 = full step)
  NormalWeighting normals = NormalWeighting::kAngle;
  /// Fold damping (explicit filter only). Where the surface folds back within one edge (the floor of a slit
  /// narrower than the edges, the rim of a thin ear), the vertex normal is the average of sheets facing
  /// apart; a tangential step slides the vertex off the fold, and the projection settles it on one side: a
  /// slit zips up and a rim recedes a little every iteration. A vertex is in a fold when two 1-ring
  /// neighbours on opposite sides of it rise out of its tangent plane by more than fold_damping_start
  /// degrees; its step falls linearly to 0 as that rise reaches fold_damping_end (docs/method.md §2.3).
  /// fold_damping_start >= 90: off, the paper's filter. On by default together with the fold guard: alone
  /// it adds self-intersections where hole rims are folds (bench/README.md, "Fold damping", "Fold guard").
  double fold_damping_start = 35;
  double fold_damping_end = 70;
  /// Explicit filter: a vertex next to a locked boundary vertex averages its 1-ring only. Its wider rings
  /// are cut off by the boundary on one side, and their centroid pulled it away from the boundary at every
  /// iteration (the frozen seams of BoundaryMode::kFixed, where the boundary cannot follow; set by the
  /// remesher there).
  bool one_ring_next_to_locked_boundary = false;
};

}  // namespace evenmesh
