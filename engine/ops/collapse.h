#pragma once
// Edge collapse: merge the endpoints a = from_vertex(h) and b = to_vertex(h) into b (a is removed), removing
// the one or two faces on the edge. Design: docs/method.md §2.1 ("Collapse") and §4.

#include "engine/mesh/mesh.h"

#include <vector>

namespace evenmesh {

/// Whether collapsing h is legal (pmp-library's is_collapse_ok plus the degenerate-component rule of Hoppe):
///  * link condition: the common neighbours of a and b are exactly the vertices opposite the edge;
///  * if a and b are both on the boundary, the edge is a boundary edge;
///  * neither face on the edge has both of its other edges on the boundary;
///  * no interior vertex opposite the edge has valence 3 (the collapse would leave it at valence 2; on a
///    closed component this is the tetrahedron case that the link condition lets through).
[[nodiscard]] bool can_collapse(const Mesh& mesh, HalfedgeId h);

/// The geometric guard, separate from can_collapse() so that callers can choose: false if moving the merged
/// vertex to p would flip a surviving face's normal (negative dot product of
/// old and new unit normals) or make a non-degenerate face's area fall below min_area; with cos_max_turn
/// above -1, also if a surviving face's normal would turn by more than the angle of that cosine.
[[nodiscard]] bool collapse_keeps_geometry(const Mesh& mesh, HalfedgeId h, const Vec3& p, double min_area,
                                           double cos_max_turn = -1);

/// Calls push(v) for every vertex of the footprint of collapsing h (repeats possible): {a, b} and all their
/// neighbours. The mutation reads and writes only halfedges incident to these vertices and their positions
/// and flags, so collapses (and other operations) with disjoint footprints may run concurrently.
template <class Sink>
void collapse_footprint(const Mesh& mesh, HalfedgeId h, Sink&& push) {
  const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
  push(a);
  push(b);
  mesh.for_each_neighbor(a, push);
  mesh.for_each_neighbor(b, push);
}

/// Appends the footprint of collapsing h to `out` (may contain repeats).
inline void collapse_footprint(const Mesh& mesh, HalfedgeId h, std::vector<VertexId>& out) {
  collapse_footprint(mesh, h, [&](VertexId v) { out.push_back(v); });
}

/// Collapses h (must satisfy can_collapse): b = to_vertex(h) survives at position p, a is removed.
/// Feature flags of merged edges are or-ed. Marks the removed vertex and faces deleted without updating
/// the mesh's live counters (see Mesh::account_deleted); returns the number of faces removed (1 or 2).
int collapse_edge_unaccounted(Mesh& mesh, HalfedgeId h, const Vec3& p);

/// Serial convenience: collapse and update the live counters. Returns the surviving vertex.
VertexId collapse_edge(Mesh& mesh, HalfedgeId h, const Vec3& p);

}  // namespace evenmesh
