#pragma once
// LowPassFiltering (the paper's Algorithm 2): the k-ring tangential low-pass filter of the iterations.
// Design: docs/method.md §2.3.

#include "engine/mesh/adjacency.h"
#include "engine/mesh/mesh.h"
#include "engine/smooth/smoothing_options.h"

#include <vector>

namespace evenmesh {

/// Reusable buffers, so repeated calls do not reallocate.
struct SmoothingScratch {
  std::vector<Vec3> normals;
  std::vector<Vec3> next_positions;
  VertexAdjacency adjacency;
};

/// Runs options.sweeps sweeps of the k-ring tangential filter (k = rings >= 1) with step options.lambda: every
/// vertex that is not on the boundary and not locked moves towards the centroid of its k-ring, ring r
/// weighted 1/r, with the displacement made exactly tangential (N_i · D_i = 0). Jacobi style: all centroids
/// read the old positions, then all vertices move. Parallel over vertices with per-thread neighbourhood
/// scratch (no per-vertex heap allocation once warm); deterministic for any thread count (each vertex sums
/// its ring in BFS order).
void tangential_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options, SmoothingScratch& scratch);

}  // namespace evenmesh
