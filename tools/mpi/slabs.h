#pragma once
// The partition of evenmesh-mpi: slabs across the longest axis of the input's bounding box, with cuts at the
// quantiles of the faces' area, so that each part expects about the same number of output faces (area /
// emid² at any interval). Pure functions, no MPI: every rank computes the same slabs from the same input.
// Design: docs/distributed.md.

#include "engine/mesh/soup.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh::mpi {

struct Slabs {
  int axis = 0;               ///< 0, 1 or 2: the longest side of the bounding box
  double low = 0, high = 0;   ///< the bounding box along the axis
  std::vector<double> cuts;   ///< parts − 1 cut positions, ascending; part i is [cuts[i−1], cuts[i])
};

/// Slabs of `parts` (>= 1) pieces of about equal face area. A face belongs to the slab of its centroid.
/// InputError when the soup has no face of positive area. The composition of the steps below for one share
/// holding every face: what the ranks compute together, each from its share of the input.
Slabs area_balanced_slabs(const TriangleSoup& soup, int parts);

// The steps, for shares of one input's faces (each rank's): their results combine by elementwise min and
// max (the bounds) and sums (the histograms), in integers, so that the slabs do not depend on how the faces
// are shared out, nor on the order of a reduction.

/// The bounding box of the vertices that the faces use: lo, then −hi (so that one elementwise minimum
/// combines shares). +infinity everywhere for no face.
std::array<double, 6> face_bounds(const TriangleSoup& share);
/// The longest side of a combined bounding box.
int longest_axis(const std::array<double, 6>& bounds);

inline constexpr std::size_t kSlabBins = std::size_t(1) << 16;
/// The area quantum of the histograms: 2^-20 of the mean face area of a surface whose area is its squared
/// diagonal. The sums stay below 2^64 while the area is under 2^44 / faces squared diagonals (4,096 of them
/// for 2^32 faces); one face counts at most 2^40 quanta.
double area_quantum(double diagonal, std::uint64_t faces);
/// The area of the share's faces in quanta, binned by their centroid into kSlabBins equal bins over
/// [low, high] along the axis.
std::vector<std::uint64_t> area_histogram(const TriangleSoup& share, int axis, double low, double high,
                                          double quantum);
/// The slabs from the summed histogram: each cut where the running area reaches its share, within its bin
/// by linear interpolation. InputError when the histogram is empty.
Slabs slabs_from_histogram(int axis, double low, double high, std::span<const std::uint64_t> histogram, int parts);

/// The coordinate along the slabs' axis of face f's centroid (the one every rank compares with the cuts).
double centroid_coordinate(const TriangleSoup& soup, std::size_t f, int axis);

/// The part whose slab holds coordinate x.
int slab_of(const Slabs& slabs, double x);

/// The width of the thinnest slab (+infinity for one part).
double thinnest_slab(const Slabs& slabs);

}  // namespace evenmesh::mpi
