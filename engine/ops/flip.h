#pragma once
// Edge flip: the interior edge a-b of triangles (a, b, c) and (b, a, d) is replaced by c-d.
// Design: docs/method.md §2.2 and §4.

#include "engine/mesh/mesh.h"

#include <vector>

namespace evenmesh {

/// Whether flipping h is legal: not a boundary edge, not a feature edge, c != d, and c-d not already an edge
/// (which also protects valence-3 vertices).
[[nodiscard]] bool can_flip(const Mesh& mesh, HalfedgeId h);
/// The geometric guard: both new triangles keep an area of at least min_area and a normal with positive dot
/// product with the mean normal of the two old triangles.
[[nodiscard]] bool flip_keeps_geometry(const Mesh& mesh, HalfedgeId h, double min_area);
/// Whether flipping h folds an edge of its quad that was not folded: the new edge c-d, or one of the four
/// outer edges (against the faces beyond them), with faces turning by more than the angle whose cosine is
/// cos_max, where the old edge a-b, or the same outer edge, turned by at most that. A CGAL-like guard
/// (its flips refuse new faces whose normals oppose their neighbours'), used by the valence stage.
[[nodiscard]] bool flip_adds_fold(const Mesh& mesh, HalfedgeId h, double cos_max);
/// Appends the footprint of flipping h to `out`: {a, b, c, d}.
void flip_footprint(const Mesh& mesh, HalfedgeId h, std::vector<VertexId>& out);

/// Flips the edge of h (must satisfy can_flip). Afterwards halfedge h runs d->b and the new edge c-d is
/// halfedge prev(h) = c->d. Face ids are kept; the halfedge ids of the two faces are reassigned.
void flip_edge(Mesh& mesh, HalfedgeId h);

}  // namespace evenmesh
