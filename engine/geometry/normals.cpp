#include "engine/geometry/normals.h"

#include "engine/core/parallel.h"
#include "engine/geometry/triangle.h"

namespace evenmesh {

Vec3 face_normal(const Mesh& mesh, FaceId f) {
  return triangle_normal(mesh.position(mesh.face_vertex(f, 0)), mesh.position(mesh.face_vertex(f, 1)),
                         mesh.position(mesh.face_vertex(f, 2)));
}

Vec3 vertex_normal(const Mesh& mesh, VertexId v, NormalWeighting weighting) {
  Vec3 n = Vec3::Zero();
  if (mesh.is_deleted(v)) return n;
  const Vec3& p = mesh.position(v);
  mesh.for_each_outgoing(v, [&](HalfedgeId h) {
    const Vec3& a = mesh.position(mesh.to_vertex(h));
    const Vec3& b = mesh.position(mesh.opposite_vertex(h));
    const Vec3 area2 = area_vector2(p, a, b);
    if (weighting == NormalWeighting::kArea) {
      n += area2;
    } else {
      const double len = area2.norm();
      if (len > 0) n += fast_angle(len, (a - p).dot(b - p)) / len * area2;
    }
  });
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

void compute_vertex_normals(const Mesh& mesh, NormalWeighting weighting, std::vector<Vec3>& out) {
  out.resize(mesh.vertex_capacity());
  parallel_for(
      std::uint32_t(0), mesh.vertex_capacity(),
      [&](std::uint32_t v) { out[v] = vertex_normal(mesh, VertexId(v), weighting); }, 2048);
}

void compute_vertex_normals(const Mesh& mesh, NormalWeighting weighting, std::span<const std::uint32_t> vertices,
                            std::vector<Vec3>& out) {
  out.assign(mesh.vertex_capacity(), Vec3::Zero());
  parallel_for(
      std::size_t(0), vertices.size(),
      [&](std::size_t i) { out[vertices[i]] = vertex_normal(mesh, VertexId(vertices[i]), weighting); }, 256);
}

}  // namespace evenmesh
