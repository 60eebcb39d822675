#pragma once
// 1-to-4 midpoint subdivision of a triangle mesh (no smoothing: the surface does not move), used to make
// large inputs for benchmarks and scaling studies from real scans (bench/README.md, "Large models").

#include "engine/mesh/mesh.h"

#include <cstddef>

namespace evenmesh {

/// One level of 1-to-4 midpoint subdivision. Every edge gets one new vertex at its exact midpoint
/// 0.5·(p + q); every face is replaced by four: one at each corner and the centre triangle of the three
/// midpoints. Boundary edges are split too, so boundaries, components, orientation and genus are kept.
///
/// Numbering: old vertices keep their ids and positions; the new vertex of an edge gets id V + (rank of the
/// edge's representative halfedge among all representatives, in halfedge order), and old face f becomes
/// faces 4f .. 4f+3 (the children at corners 0, 1, 2, then the centre). Flags: per-halfedge flags (feature
/// edges) are inherited by both halves of an edge; old vertices keep theirs, a new vertex gets
/// kVertexFeature when its edge is a feature edge, and new interior edges and all faces get none.
/// Counts: V' = V + E, F' = 4F, E' = 2E + 3F.
///
/// The input may contain deleted elements (it is compacted into a copy first). Parallel over faces and
/// edges; the output is identical for every thread count. O(V + F) time; memory: the output plus one 32-bit
/// edge index per input halfedge. Throws InputError when the output would exceed the 32-bit index space
/// (4F faces, 12F halfedges).
Mesh subdivide(const Mesh& mesh);

/// Subdivides until the mesh has at least `min_faces` faces (0 levels when it already has them or has no
/// faces). `levels`, when given, receives the number of levels applied.
Mesh subdivide_to(const Mesh& mesh, std::size_t min_faces, int* levels = nullptr);

}  // namespace evenmesh
