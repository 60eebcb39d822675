#include "engine/remesh/edge_scope.h"

#include "engine/stats/edge_stats.h"

#include <algorithm>

namespace evenmesh {

std::vector<HalfedgeId> scoped_bad_edges(const Mesh& mesh, double emin, double emax, const EdgeScope& scope) {
  std::vector<HalfedgeId> edges = out_of_interval_edges(mesh, emin, emax);
  if (scope.restricts()) std::erase_if(edges, [&](HalfedgeId h) { return scope.excludes(mesh, h); });
  return edges;
}

std::size_t scoped_bad_count(const Mesh& mesh, double emin, double emax, const EdgeScope& scope) {
  if (!scope.restricts()) return edge_length_stats(mesh, emin, emax).bad();
  return scoped_bad_edges(mesh, emin, emax, scope).size();
}

}  // namespace evenmesh
