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
  const std::size_t size = first + std::size_t(n);
  grow_parallel(position_, size, Vec3(Vec3::Zero()));
  grow_parallel(vertex_halfedge_, size, kInvalidIndex);
  grow_parallel(vertex_flags_, size, std::uint8_t(0));
  return VertexId(first);
}

FaceId Mesh::add_faces(std::uint32_t n) {
  const std::uint32_t first = face_capacity();
  EVENMESH_CHECK(3 * (std::uint64_t(first) + n) < kInvalidIndex, "face index space exhausted");
  const std::size_t size = first + std::size_t(n);
  grow_parallel(corner_vertex_, 3 * size, kInvalidIndex);
  grow_parallel(opposite_, 3 * size, kInvalidIndex);
  grow_parallel(halfedge_flags_, 3 * size, std::uint8_t(0));
  grow_parallel(face_flags_, size, std::uint8_t(0));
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
  const auto live_vertex = [&](std::uint32_t v) { return !(vertex_flags_[v] & kVertexDeleted); };
  const auto live_face = [&](std::uint32_t f) { return !(face_flags_[f] & kFaceDeleted); };
  const std::vector<std::uint32_t> vertex_old = parallel_filter(std::uint32_t(0), vertex_capacity(), live_vertex);
  const std::vector<std::uint32_t> face_old = parallel_filter(std::uint32_t(0), face_capacity(), live_face);
  maps.vertex.assign(vertex_capacity(), kInvalidIndex);
  maps.face.assign(face_capacity(), kInvalidIndex);
  parallel_for(
      std::size_t(0), vertex_old.size(), [&](std::size_t i) { maps.vertex[vertex_old[i]] = std::uint32_t(i); }, 8192);
  parallel_for(
      std::size_t(0), face_old.size(), [&](std::size_t j) { maps.face[face_old[j]] = std::uint32_t(j); }, 8192);
  gather(vertex_old, face_old, maps.vertex, &maps.face);
  return maps;
}

void Mesh::gather(const std::vector<std::uint32_t>& vertex_old, const std::vector<std::uint32_t>& face_old,
                  const std::vector<std::uint32_t>& vertex_new, const std::vector<std::uint32_t>* face_new) {
  const auto nv = std::uint32_t(vertex_old.size()), nf = std::uint32_t(face_old.size());
  EVENMESH_CHECK(nv == num_vertices() && nf == num_faces(), "gather needs every live element exactly once");
  EVENMESH_CHECK(vertex_new.size() == vertex_capacity() && (!face_new || face_new->size() == face_capacity()),
                 "gather needs maps with one entry per slot");
  // Relations are renumbered in place first, on the live elements only (each is written by one task), so
  // that the inverse face map can go before the arrays are rebuilt: the peak memory of a renumbering is
  // while one new array exists next to the old ones, and the maps are then all that is beside them.
  {
    std::vector<std::uint32_t> own_face_new;
    if (!face_new) {
      own_face_new.assign(face_capacity(), kInvalidIndex);
      parallel_for(
          std::uint32_t(0), nf, [&](std::uint32_t j) { own_face_new[face_old[j]] = j; }, 8192);
      face_new = &own_face_new;
    }
    const std::vector<std::uint32_t>& fnew = *face_new;
    auto new_halfedge = [&](std::uint32_t h) { return h == kInvalidIndex ? kInvalidIndex : 3 * fnew[h / 3] + h % 3; };
    parallel_for(
        std::uint32_t(0), nf,
        [&](std::uint32_t j) {
          const std::size_t h0 = 3 * std::size_t(face_old[j]);
          for (std::size_t h = h0; h < h0 + 3; ++h) {
            corner_vertex_[h] = vertex_new[corner_vertex_[h]];
            opposite_[h] = new_halfedge(opposite_[h]);
          }
        },
        8192);
    parallel_for(
        std::uint32_t(0), nv,
        [&](std::uint32_t i) {
          std::uint32_t& h = vertex_halfedge_[vertex_old[i]];
          h = new_halfedge(h);
        },
        8192);
  }

  // One field at a time, so that only one new array exists next to the old ones (peak memory).
  auto gather_field = [](auto& field, std::size_t n, auto&& value_of) {
    std::remove_reference_t<decltype(field)> out(n);
    parallel_for(
        std::size_t(0), n, [&](std::size_t k) { out[k] = value_of(k); }, 8192);
    field.swap(out);
  };
  auto old_halfedge = [&](std::size_t k) { return 3 * std::size_t(face_old[k / 3]) + k % 3; };
  gather_field(corner_vertex_, 3 * std::size_t(nf), [&](std::size_t k) { return corner_vertex_[old_halfedge(k)]; });
  gather_field(opposite_, 3 * std::size_t(nf), [&](std::size_t k) { return opposite_[old_halfedge(k)]; });
  gather_field(halfedge_flags_, 3 * std::size_t(nf), [&](std::size_t k) { return halfedge_flags_[old_halfedge(k)]; });
  gather_field(face_flags_, nf, [&](std::size_t j) { return face_flags_[face_old[j]]; });
  gather_field(vertex_halfedge_, nv, [&](std::size_t i) { return vertex_halfedge_[vertex_old[i]]; });
  gather_field(position_, nv, [&](std::size_t i) { return position_[vertex_old[i]]; });
  gather_field(vertex_flags_, nv, [&](std::size_t i) { return vertex_flags_[vertex_old[i]]; });
  deleted_vertices_ = 0;
  deleted_faces_ = 0;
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
