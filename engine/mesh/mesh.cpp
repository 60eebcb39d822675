#include "engine/mesh/mesh.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

namespace evenmesh {

std::size_t Mesh::num_edges() const {
  return deterministic_reduce<std::size_t>(
      std::uint32_t(0), halfedge_capacity(), 0,
      [&](std::size_t& acc, std::uint32_t h) {
        const HalfedgeId hh(h);
        if (!is_deleted(hh) && is_edge_representative(hh)) ++acc;
      },
      [](std::size_t a, std::size_t b) { return a + b; }, 1 << 16);
}

int Mesh::valence(VertexId v) const {
  int n = 0;
  for_each_neighbor(v, [&](VertexId) { ++n; });
  return n;
}

void Mesh::set_edge_flags(HalfedgeId h, std::uint8_t flags) {
  halfedge_flags_[h.idx()] = flags;
  const HalfedgeId o = opposite(h);
  if (o.valid()) halfedge_flags_[o.idx()] = flags;
}

HalfedgeId Mesh::find_halfedge(VertexId a, VertexId b) const {
  HalfedgeId found;
  for_each_outgoing(a, [&](HalfedgeId h) {
    if (to_vertex(h) != b) return true;
    found = h;
    return false;
  });
  return found;
}

HalfedgeId Mesh::find_edge(VertexId a, VertexId b) const {
  const HalfedgeId h = find_halfedge(a, b);
  return h.valid() ? h : find_halfedge(b, a);
}

VertexId Mesh::add_vertices(std::uint32_t n) {
  const std::uint32_t first = vertex_capacity();
  EVENMESH_CHECK(std::uint64_t(first) + n < kInvalidIndex, "vertex index space exhausted");
  position_.resize(first + n, Vec3::Zero());
  vertex_halfedge_.resize(first + n, kInvalidIndex);
  vertex_flags_.resize(first + n, 0);
  return VertexId(first);
}

FaceId Mesh::add_faces(std::uint32_t n) {
  const std::uint32_t first = face_capacity();
  EVENMESH_CHECK(3 * (std::uint64_t(first) + n) < kInvalidIndex, "face index space exhausted");
  corner_vertex_.resize(3 * (first + n), kInvalidIndex);
  opposite_.resize(3 * (first + n), kInvalidIndex);
  halfedge_flags_.resize(3 * (first + n), 0);
  face_flags_.resize(first + n, 0);
  return FaceId(first);
}

void Mesh::adjust_outgoing_halfedge(VertexId v) {
  const HalfedgeId start = halfedge(v);
  HalfedgeId h = start;
  while (true) {
    const HalfedgeId o = opposite(h);
    if (!o.valid()) break;  // h is the boundary halfedge of v
    h = next(o);
    if (h == start) return;  // interior vertex: any outgoing halfedge will do
  }
  set_halfedge(v, h);
}

CompactionMaps Mesh::compact() {
  CompactionMaps maps;
  maps.vertex.assign(vertex_capacity(), kInvalidIndex);
  maps.face.assign(face_capacity(), kInvalidIndex);
  std::uint32_t nv = 0, nf = 0;
  for (std::uint32_t v = 0; v < vertex_capacity(); ++v)
    if (!(vertex_flags_[v] & kVertexDeleted)) maps.vertex[v] = nv++;
  for (std::uint32_t f = 0; f < face_capacity(); ++f)
    if (!(face_flags_[f] & kFaceDeleted)) maps.face[f] = nf++;

  auto remap_halfedge = [&](std::uint32_t h) {
    return h == kInvalidIndex ? kInvalidIndex : 3 * maps.face[h / 3] + h % 3;
  };

  // Faces move only towards lower indices, so in-place forward compaction is safe for the face arrays.
  // Vertex halfedges and opposites are remapped through the maps before being moved.
  for (std::uint32_t f = 0; f < face_capacity(); ++f) {
    const std::uint32_t nfid = maps.face[f];
    if (nfid == kInvalidIndex) continue;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t oh = 3 * f + i, nh = 3 * nfid + i;
      corner_vertex_[nh] = maps.vertex[corner_vertex_[oh]];
      opposite_[nh] = remap_halfedge(opposite_[oh]);
      halfedge_flags_[nh] = halfedge_flags_[oh];
    }
    face_flags_[nfid] = face_flags_[f];
  }
  for (std::uint32_t v = 0; v < vertex_capacity(); ++v) {
    const std::uint32_t nvid = maps.vertex[v];
    if (nvid == kInvalidIndex) continue;
    vertex_halfedge_[nvid] = remap_halfedge(vertex_halfedge_[v]);
    position_[nvid] = position_[v];
    vertex_flags_[nvid] = vertex_flags_[v];
  }
  corner_vertex_.resize(3 * std::size_t(nf));
  opposite_.resize(3 * std::size_t(nf));
  halfedge_flags_.resize(3 * std::size_t(nf));
  face_flags_.resize(nf);
  vertex_halfedge_.resize(nv);
  position_.resize(nv);
  vertex_flags_.resize(nv);
  deleted_vertices_ = 0;
  deleted_faces_ = 0;
  return maps;
}

void Mesh::reserve(std::uint32_t vertices, std::uint32_t faces) {
  position_.reserve(vertices);
  vertex_halfedge_.reserve(vertices);
  vertex_flags_.reserve(vertices);
  corner_vertex_.reserve(3 * std::size_t(faces));
  opposite_.reserve(3 * std::size_t(faces));
  halfedge_flags_.reserve(3 * std::size_t(faces));
  face_flags_.reserve(faces);
}

std::size_t Mesh::memory_bytes() const {
  return corner_vertex_.capacity() * 4 + opposite_.capacity() * 4 + halfedge_flags_.capacity() +
         face_flags_.capacity() + vertex_halfedge_.capacity() * 4 + position_.capacity() * sizeof(Vec3) +
         vertex_flags_.capacity();
}

}  // namespace evenmesh
