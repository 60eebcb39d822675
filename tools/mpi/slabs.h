#pragma once
// The partition of evenmesh-mpi: slabs across the longest axis of the input's bounding box, with cuts at the
// quantiles of the faces' area, so that each part expects about the same number of output faces (area /
// emid² at any interval). Pure functions, no MPI: every rank computes the same slabs from the same input.
// Design: docs/distributed.md.

#include "engine/mesh/soup.h"

#include <cstddef>
#include <vector>

namespace evenmesh::mpi {

struct Slabs {
  int axis = 0;               ///< 0, 1 or 2: the longest side of the bounding box
  double low = 0, high = 0;   ///< the bounding box along the axis
  std::vector<double> cuts;   ///< parts − 1 cut positions, ascending; part i is [cuts[i−1], cuts[i])
};

/// Slabs of `parts` (>= 1) pieces of about equal face area. A face belongs to the slab of its centroid.
/// InputError when the soup has no face of positive area.
Slabs area_balanced_slabs(const TriangleSoup& soup, int parts);

/// The coordinate along the slabs' axis of face f's centroid (the one every rank compares with the cuts).
double centroid_coordinate(const TriangleSoup& soup, std::size_t f, int axis);

/// The part whose slab holds coordinate x.
int slab_of(const Slabs& slabs, double x);

/// The width of the thinnest slab (+infinity for one part).
double thinnest_slab(const Slabs& slabs);

}  // namespace evenmesh::mpi
