#pragma once
// Per-vertex unit normals of a Mesh.

#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"

#include <vector>

namespace evenmesh {

/// Unit normal of every vertex slot (zero for deleted or isolated vertices, and where the weighted sum
/// vanishes). Angle-weighted: each incident face's unit normal weighted by the corner angle at the vertex
/// (pmp-library's vertex_normal; the angle from fast_angle, accurate to 1e-6 rad); area-weighted: by the face area. Parallel, deterministic (each vertex
/// sums its faces in rotation order). `out` is resized to vertex_capacity().
void compute_vertex_normals(const Mesh& mesh, NormalWeighting weighting, std::vector<Vec3>& out);

/// Unit normal of one vertex, weighted as compute_vertex_normals does (zero for a deleted or isolated vertex).
[[nodiscard]] Vec3 vertex_normal(const Mesh& mesh, VertexId v, NormalWeighting weighting);

/// Unit normal of face f (zero if degenerate).
[[nodiscard]] Vec3 face_normal(const Mesh& mesh, FaceId f);

}  // namespace evenmesh
