#include "engine/mesh/subdivide.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace evenmesh {
namespace {

constexpr std::size_t kChunk = std::size_t(1) << 16;  // halfedges per chunk of the edge-rank scan

/// rank[h] = number of edge representatives before h, for every representative h (other entries unused).
/// A chunked count, a serial scan over the chunk totals and a parallel fill: independent of the threads.
std::uint32_t rank_edges(const Mesh& mesh, std::vector<std::uint32_t>& rank) {
  const std::size_t nh = mesh.halfedge_capacity();
  rank.assign(nh, kInvalidIndex);
  const std::size_t chunks = (nh + kChunk - 1) / kChunk;
  std::vector<std::uint32_t> counts(chunks, 0), offsets;
  parallel_for(
      std::size_t(0), chunks,
      [&](std::size_t c) {
        std::uint32_t n = 0;
        for (std::size_t h = c * kChunk, end = std::min(nh, (c + 1) * kChunk); h < end; ++h)
          if (mesh.is_edge_representative(HalfedgeId(std::uint32_t(h)))) ++n;
        counts[c] = n;
      },
      1);
  const std::uint32_t edges = exclusive_scan(counts, offsets);
  parallel_for(
      std::size_t(0), chunks,
      [&](std::size_t c) {
        std::uint32_t next = offsets[c];
        for (std::size_t h = c * kChunk, end = std::min(nh, (c + 1) * kChunk); h < end; ++h)
          if (mesh.is_edge_representative(HalfedgeId(std::uint32_t(h)))) rank[h] = next++;
      },
      1);
  return edges;
}

/// The new halfedges of old halfedge 3f+i (from corner i to corner i+1 of f). Child face 4f+i is
/// (c_i, m_i, m_{i+2}) and the centre 4f+3 is (m_0, m_1, m_2), so:
///   first half  c_i -> m_i       = 12f + 3i
///   second half m_i -> c_{i+1}   = 12f + 3((i+1) mod 3) + 2
///   interior    m_i -> m_{i+2}   = 12f + 3i + 1, twin of the centre's m_{i+2} -> m_i = 12f + 9 + (i+2) mod 3
std::uint32_t first_half(std::uint32_t h) { return 12 * (h / 3) + 3 * (h % 3); }
std::uint32_t second_half(std::uint32_t h) { return 12 * (h / 3) + 3 * ((h % 3 + 1) % 3) + 2; }

Mesh subdivide_compact(const Mesh& in) {
  const std::uint32_t nv = in.vertex_capacity(), nf = in.face_capacity();
  if (std::uint64_t(12) * nf >= kInvalidIndex)
    throw InputError("subdivide: " + std::to_string(nf) + " faces would give " + std::to_string(4 * std::uint64_t(nf)) +
                     " faces, beyond the 32-bit index space");
  std::vector<std::uint32_t> rank;
  const std::uint32_t ne = rank_edges(in, rank);
  if (std::uint64_t(nv) + ne >= kInvalidIndex) throw InputError("subdivide: too many vertices for 32-bit indices");
  // The midpoint vertex of the edge of halfedge h.
  auto midpoint_of = [&](std::uint32_t h) { return VertexId(nv + rank[in.edge(HalfedgeId(h)).idx()]); };

  Mesh out;
  out.reserve(nv + ne, 4 * nf);  // exact sizes: add_* would otherwise leave 1/8 of slack
  out.add_vertices(nv + ne);
  out.add_faces(4 * nf);

  // Old vertices: same id, position and flags; outgoing halfedge = first half of the old one (a boundary
  // halfedge stays one, so the boundary-vertex invariant carries over).
  parallel_for(
      std::uint32_t(0), nv,
      [&](std::uint32_t v) {
        const VertexId vv(v);
        out.position(vv) = in.position(vv);
        out.set_vertex_flags(vv, in.vertex_flags(vv));
        const HalfedgeId h = in.halfedge(vv);
        if (h.valid()) out.set_halfedge(vv, HalfedgeId(first_half(h.idx())));
      },
      8192);

  // Faces: corners, interior twins, inherited halfedge flags.
  parallel_for(
      std::uint32_t(0), nf,
      [&](std::uint32_t f) {
        VertexId c[3], m[3];
        for (std::uint32_t i = 0; i < 3; ++i) {
          c[i] = in.face_vertex(FaceId(f), int(i));
          m[i] = midpoint_of(3 * f + i);
        }
        for (std::uint32_t i = 0; i < 3; ++i) out.set_face_vertices(FaceId(4 * f + i), c[i], m[i], m[(i + 2) % 3]);
        out.set_face_vertices(FaceId(4 * f + 3), m[0], m[1], m[2]);
        for (std::uint32_t i = 0; i < 3; ++i) {
          out.link_opposite(HalfedgeId(12 * f + 3 * i + 1), HalfedgeId(12 * f + 9 + (i + 2) % 3));
          const std::uint8_t flags = in.halfedge_flags(HalfedgeId(3 * f + i));
          out.set_halfedge_flags(HalfedgeId(first_half(3 * f + i)), flags);
          out.set_halfedge_flags(HalfedgeId(second_half(3 * f + i)), flags);
        }
      },
      4096);

  // Edges, once each from the representative: the midpoint and the twins of the four halves.
  parallel_for(
      std::uint32_t(0), in.halfedge_capacity(),
      [&](std::uint32_t h) {
        const HalfedgeId hh(h);
        if (!in.is_edge_representative(hh)) return;
        const VertexId m(nv + rank[h]);
        const VertexId a = in.from_vertex(hh), b = in.to_vertex(hh);
        out.position(m) = 0.5 * (in.position(a) + in.position(b));
        const std::uint8_t flags = in.halfedge_flags(hh);
        out.set_vertex_flags(m, (flags & kEdgeFeature) ? std::uint8_t(kVertexFeature) : std::uint8_t(0));
        out.set_halfedge(m, HalfedgeId(second_half(h)));  // the boundary half when the edge is a boundary
        const HalfedgeId o = in.opposite(hh);
        if (!o.valid()) return;
        out.link_opposite(HalfedgeId(first_half(h)), HalfedgeId(second_half(o.idx())));
        out.link_opposite(HalfedgeId(second_half(h)), HalfedgeId(first_half(o.idx())));
      },
      8192);
  return out;
}

}  // namespace

Mesh subdivide(const Mesh& mesh) {
  if (!mesh.has_garbage()) return subdivide_compact(mesh);
  Mesh copy = mesh;
  copy.compact();
  return subdivide_compact(copy);
}

Mesh subdivide_to(const Mesh& mesh, std::size_t min_faces, int* levels) {
  if (levels) *levels = 0;
  if (mesh.num_faces() == 0 || mesh.num_faces() >= min_faces) return mesh;
  Mesh current = subdivide(mesh);  // no copy of the input: only two levels exist at any time
  int n = 1;
  while (current.num_faces() < min_faces) {
    current = subdivide(current);
    ++n;
  }
  if (levels) *levels = n;
  return current;
}

}  // namespace evenmesh
