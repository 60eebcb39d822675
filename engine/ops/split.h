#pragma once
// Stellar edge split: insert a vertex on an edge and connect it to the opposite vertex or vertices. An
// interior edge turns 2 triangles into 4, a boundary edge 1 into 2. Always topologically legal.
// Design: docs/method.md §2.1 ("Split") and §4.

#include "engine/mesh/mesh.h"

#include <vector>

namespace evenmesh {

/// New elements one split needs.
struct SplitIds {
  VertexId vertex;
  FaceId face0;  ///< new face on h's side
  FaceId face1;  ///< new face on the opposite side (unused for a boundary edge)
};

/// Number of new faces splitting h's edge creates (1 on a boundary, else 2).
[[nodiscard]] inline int split_new_faces(const Mesh& mesh, HalfedgeId h) { return mesh.is_boundary(h) ? 1 : 2; }

/// Calls push(v) for every vertex of the footprint of splitting h's edge: the vertices of the one or two
/// faces on the edge ({a, b, c, d}). The mutation reads and writes only positions of these vertices,
/// halfedges incident to them, and the new elements; so splits (and other operations) with disjoint
/// footprints may run concurrently once the new elements are allocated.
template <class Sink>
void split_footprint(const Mesh& mesh, HalfedgeId h, Sink&& push) {
  push(mesh.from_vertex(h));
  push(mesh.to_vertex(h));
  push(mesh.opposite_vertex(h));
  if (const HalfedgeId o = mesh.opposite(h); o.valid()) push(mesh.opposite_vertex(o));
}

/// Appends the footprint of splitting h's edge to `out`.
inline void split_footprint(const Mesh& mesh, HalfedgeId h, std::vector<VertexId>& out) {
  split_footprint(mesh, h, [&](VertexId v) { out.push_back(v); });
}

/// Splits the edge of h = a->b at position p with pre-allocated ids; returns the new vertex v.
/// h keeps its id and becomes a->v, and its face keeps its id; the new vertex and the one (boundary) or two
/// new faces are those of `ids`, so that a parallel caller can hand out ids by prefix sum. Feature flags of
/// the edge go to both halves.
VertexId split_edge(Mesh& mesh, HalfedgeId h, const Vec3& p, const SplitIds& ids);

/// Serial convenience: allocates the new elements, then splits.
VertexId split_edge(Mesh& mesh, HalfedgeId h, const Vec3& p);

}  // namespace evenmesh
