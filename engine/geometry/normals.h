#pragma once
// Per-vertex unit normals of a Mesh.

#include "engine/mesh/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

/// [A8] Vertex normal weighting.
enum class NormalWeighting {
  kAngle,  ///< angle-weighted (default)
  kArea,   ///< area-weighted
};

/// Unit normal of every vertex slot (zero for deleted or isolated vertices, and where the weighted sum
/// vanishes). Angle-weighted: each incident face's unit normal weighted by the corner angle at the vertex
/// (pmp-library's vertex_normal; the angle from fast_angle, accurate to 1e-6 rad); area-weighted: by the face area.
/// Parallel, deterministic (each vertex sums its faces in rotation order). `out` is resized to vertex_capacity().
void compute_vertex_normals(const Mesh& mesh, NormalWeighting weighting, std::vector<Vec3>& out);

/// The same for the listed vertex ids only (each at most once); every other slot of `out` is zero. For
/// stages that touch a few thousand vertices of a large mesh, where all normals would cost O(V) each time.
void compute_vertex_normals(const Mesh& mesh, NormalWeighting weighting, std::span<const std::uint32_t> vertices,
                            std::vector<Vec3>& out);

/// Unit normal of one vertex, weighted as compute_vertex_normals does (zero for a deleted or isolated vertex).
[[nodiscard]] Vec3 vertex_normal(const Mesh& mesh, VertexId v, NormalWeighting weighting);

/// Unit normal of face f (zero if degenerate).
[[nodiscard]] Vec3 face_normal(const Mesh& mesh, FaceId f);

}  // namespace evenmesh
