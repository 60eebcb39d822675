#include "engine/mesh/snapshot.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/mesh/build.h"

#include <algorithm>

namespace evenmesh {

MeshSnapshot::MeshSnapshot(const Mesh& mesh) {
  const std::vector<std::uint32_t> live_vertices = parallel_filter(
      std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t v) { return !mesh.is_deleted(VertexId(v)); });
  const std::vector<std::uint32_t> live_faces = parallel_filter(
      std::uint32_t(0), mesh.face_capacity(), [&](std::uint32_t f) { return !mesh.is_deleted(FaceId(f)); });
  std::vector<std::uint32_t> vertex_new(mesh.has_garbage() ? mesh.vertex_capacity() : 0, kInvalidIndex);
  if (!vertex_new.empty())
    parallel_for(
        std::size_t(0), live_vertices.size(), [&](std::size_t i) { vertex_new[live_vertices[i]] = std::uint32_t(i); },
        8192);
  const auto new_vertex = [&](VertexId v) { return vertex_new.empty() ? v.idx() : vertex_new[v.idx()]; };

  auto soup = std::make_shared<TriangleSoup>();
  soup->positions.resize(live_vertices.size());
  parallel_for(
      std::size_t(0), live_vertices.size(),
      [&](std::size_t i) { soup->positions[i] = mesh.position(VertexId(live_vertices[i])); }, 8192);
  soup->triangles.resize(live_faces.size());
  parallel_for(
      std::size_t(0), live_faces.size(),
      [&](std::size_t j) {
        const FaceId f(live_faces[j]);
        soup->triangles[j] = {new_vertex(mesh.face_vertex(f, 0)), new_vertex(mesh.face_vertex(f, 1)),
                              new_vertex(mesh.face_vertex(f, 2))};
      },
      8192);
  soup_ = std::move(soup);

  // Flags only where some are set: most meshes carry none, and then the snapshot holds none.
  const auto vertex_flags = [&](std::size_t i) {
    return std::uint8_t(mesh.vertex_flags(VertexId(live_vertices[i])) & ~kVertexDeleted);
  };
  const auto halfedge_flags = [&](std::size_t k) {
    return mesh.halfedge_flags(Mesh::halfedge(FaceId(live_faces[k / 3]), int(k % 3)));
  };
  // (A snapshot is taken after every improving iteration, so these scans run in parallel too.)
  const auto any_set = [](std::size_t n, auto&& flag_of) {
    return deterministic_reduce<bool>(
        std::size_t(0), n, false, [&](bool& any, std::size_t i) { any = any || flag_of(i) != 0; },
        [](bool x, bool y) { return x || y; }, 16384);
  };
  const auto copy_flags = [](std::vector<std::uint8_t>& out, std::size_t n, auto&& flag_of) {
    out.resize(n);
    parallel_for(
        std::size_t(0), n, [&](std::size_t i) { out[i] = flag_of(i); }, 16384);
  };
  if (any_set(live_vertices.size(), vertex_flags)) copy_flags(vertex_flags_, live_vertices.size(), vertex_flags);
  if (any_set(3 * live_faces.size(), halfedge_flags))
    copy_flags(halfedge_flags_, 3 * live_faces.size(), halfedge_flags);
}

Mesh MeshSnapshot::restore() const {
  if (empty()) return Mesh();
  // The snapshot came from a valid mesh, so the build repairs nothing: faces and their corners keep their
  // order; only vertices without a face (there are none in a remeshed surface) would be dropped.
  BuildOptions options;
  options.reorient = false;
  BuildResult built = build_mesh(*soup_, options, "mesh snapshot");
  Mesh& mesh = built.mesh;
  EVENMESH_CHECK(mesh.num_faces() == soup_->triangles.size(), "a mesh snapshot lost faces when it was restored");
  if (!vertex_flags_.empty())
    for (std::size_t i = 0; i < vertex_flags_.size(); ++i)
      if (const std::uint32_t v = built.vertex_map[i]; v != kInvalidIndex)
        mesh.set_vertex_flags(VertexId(v), std::uint8_t(mesh.vertex_flags(VertexId(v)) | vertex_flags_[i]));
  if (!halfedge_flags_.empty())
    for (std::size_t k = 0; k < halfedge_flags_.size(); ++k)
      mesh.set_halfedge_flags(HalfedgeId(std::uint32_t(k)), halfedge_flags_[k]);
  return std::move(built.mesh);
}

std::size_t MeshSnapshot::memory_bytes() const {
  const std::size_t soup =
      soup_ ? soup_->positions.capacity() * sizeof(Vec3) + soup_->triangles.capacity() * sizeof(Triangle) : 0;
  return soup + vertex_flags_.capacity() + halfedge_flags_.capacity();
}

}  // namespace evenmesh
