#pragma once
// Edge-length statistics and the out-of-interval edges of a mesh.

#include "engine/mesh/mesh.h"

#include <cstddef>
#include <vector>

namespace evenmesh {

/// Edge-length statistics of a mesh against [emin, emax].
struct EdgeLengthStats {
  std::size_t edges = 0;
  double mean = 0, std_dev = 0, min = 0, max = 0;  ///< population standard deviation
  std::size_t short_edges = 0;                     ///< |e| < emin
  std::size_t long_edges = 0;                      ///< |e| > emax
  [[nodiscard]] std::size_t bad() const { return short_edges + long_edges; }
};

/// Length of the edge of h.
[[nodiscard]] inline double edge_length(const Mesh& mesh, HalfedgeId h) {
  return (mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h))).norm();
}

/// Mean, population standard deviation, min, max, and the short (< emin) and long (> emax) counts over all
/// live edges. Parallel; bit-identical for any thread count.
EdgeLengthStats edge_length_stats(const Mesh& mesh, double emin, double emax);

/// Mean edge length (parallel, deterministic). 0 for a mesh without edges.
double mean_edge_length(const Mesh& mesh);

/// The edges with length < emin or > emax (strict), as representative halfedges in ascending order.
std::vector<HalfedgeId> out_of_interval_edges(const Mesh& mesh, double emin, double emax);

}  // namespace evenmesh
