#pragma once
// The compact array-based halfedge mesh (a corner table) for triangle meshes with boundary.
// Design: docs/architecture.md, "The mesh".

#include "engine/core/pod_vector.h"
#include "engine/core/types.h"

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace evenmesh {

/// Per-vertex flag bits.
enum VertexFlag : std::uint8_t {
  kVertexDeleted = 1u << 0,
  kVertexLocked = 1u << 1,   ///< position may not change (features, user constraints)
  kVertexFeature = 1u << 2,  ///< lies on a feature (crease or corner); reserved for feature preservation
};

/// Per-face flag bits.
enum FaceFlag : std::uint8_t {
  kFaceDeleted = 1u << 0,
};

/// Per-halfedge flag bits. Edge flags are kept on both halfedges of an edge.
enum HalfedgeFlag : std::uint8_t {
  kEdgeFeature = 1u << 0,  ///< a crease or user-marked edge: never flipped or collapsed across
};

/// Old-to-new index maps returned by Mesh::compact(); kInvalidIndex marks removed elements.
struct CompactionMaps {
  std::vector<std::uint32_t> vertex;
  std::vector<std::uint32_t> face;
};

/// A triangle mesh with boundary as a corner table: face f owns halfedges 3f, 3f+1, 3f+2, halfedge h starts
/// at from_vertex(h) and ends at the next corner's vertex, and an edge is named by the smaller of its
/// halfedges (EdgeId), a boundary edge by its only halfedge (no boundary halfedges are stored). Faces are
/// counter-clockwise seen from outside. Deleted elements stay as tombstones until compact().
///
/// Thread safety: const member functions may be called concurrently. Mutations of disjoint footprints (see
/// engine/ops) may run concurrently once their storage has been allocated with add_vertices() and
/// add_faces(); nothing else may.
class Mesh {
 public:
  Mesh() = default;

  // ---- sizes -------------------------------------------------------------------------------------------
  /// Number of vertex slots, including deleted ones. Valid vertex ids are 0 .. vertex_capacity()-1.
  [[nodiscard]] std::uint32_t vertex_capacity() const { return std::uint32_t(position_.size()); }
  /// Number of face slots, including deleted ones.
  [[nodiscard]] std::uint32_t face_capacity() const { return std::uint32_t(face_flags_.size()); }
  /// Number of halfedge slots (3 per face slot).
  [[nodiscard]] std::uint32_t halfedge_capacity() const { return std::uint32_t(corner_vertex_.size()); }
  /// Live counts. O(1): maintained by the mutators.
  [[nodiscard]] std::uint32_t num_vertices() const { return vertex_capacity() - deleted_vertices_; }
  [[nodiscard]] std::uint32_t num_faces() const { return face_capacity() - deleted_faces_; }
  /// Number of live undirected edges. O(halfedges).
  [[nodiscard]] std::size_t num_edges() const;
  [[nodiscard]] bool has_garbage() const { return deleted_vertices_ + deleted_faces_ > 0; }

  // ---- arithmetic navigation ------------------------------------------------------------------------------
  [[nodiscard]] static FaceId face(HalfedgeId h) { return FaceId(h.idx() / 3); }
  [[nodiscard]] static HalfedgeId halfedge(FaceId f, int corner = 0) { return HalfedgeId(3 * f.idx() + corner); }
  [[nodiscard]] static HalfedgeId next(HalfedgeId h) {
    const std::uint32_t i = h.idx();
    return HalfedgeId(i % 3 == 2 ? i - 2 : i + 1);
  }
  [[nodiscard]] static HalfedgeId prev(HalfedgeId h) {
    const std::uint32_t i = h.idx();
    return HalfedgeId(i % 3 == 0 ? i + 2 : i - 1);
  }

  // ---- stored relations ----------------------------------------------------------------------------------
  [[nodiscard]] VertexId from_vertex(HalfedgeId h) const { return VertexId(corner_vertex_[h.idx()]); }
  [[nodiscard]] VertexId to_vertex(HalfedgeId h) const { return from_vertex(next(h)); }
  /// The vertex of the face of h that is not on h.
  [[nodiscard]] VertexId opposite_vertex(HalfedgeId h) const { return from_vertex(prev(h)); }
  [[nodiscard]] HalfedgeId opposite(HalfedgeId h) const { return HalfedgeId(opposite_[h.idx()]); }
  [[nodiscard]] bool is_boundary(HalfedgeId h) const { return opposite_[h.idx()] == kInvalidIndex; }
  [[nodiscard]] HalfedgeId halfedge(VertexId v) const { return HalfedgeId(vertex_halfedge_[v.idx()]); }
  [[nodiscard]] VertexId face_vertex(FaceId f, int corner) const {
    return VertexId(corner_vertex_[3 * f.idx() + corner]);
  }

  /// The next outgoing halfedge of from_vertex(h), counter-clockwise: opposite(prev(h)) (invalid at the
  /// boundary).
  [[nodiscard]] HalfedgeId ccw_rotated(HalfedgeId h) const { return opposite(prev(h)); }
  /// The next outgoing halfedge clockwise: next(opposite(h)), or invalid when h is on the boundary.
  [[nodiscard]] HalfedgeId cw_rotated(HalfedgeId h) const {
    const HalfedgeId o = opposite(h);
    return o.valid() ? next(o) : HalfedgeId();
  }

  // ---- edges ----------------------------------------------------------------------------------------------
  [[nodiscard]] EdgeId edge(HalfedgeId h) const {
    const std::uint32_t o = opposite_[h.idx()];
    return EdgeId(o < h.idx() ? o : h.idx());
  }
  [[nodiscard]] static HalfedgeId halfedge(EdgeId e) { return HalfedgeId(e.idx()); }
  /// True when h is the halfedge that names its edge (smaller index, or boundary).
  [[nodiscard]] bool is_edge_representative(HalfedgeId h) const { return edge(h).idx() == h.idx(); }
  [[nodiscard]] bool is_boundary(EdgeId e) const { return is_boundary(halfedge(e)); }

  // ---- vertices -----------------------------------------------------------------------------------------
  /// A vertex is on the boundary when one of its edges is. Requires the vertex to be live and used.
  [[nodiscard]] bool is_boundary(VertexId v) const { return is_boundary(halfedge(v)); }
  /// Whether h's edge is a curve the remesher keeps: the boundary or a feature (kEdgeFeature).
  [[nodiscard]] bool is_curve_edge(HalfedgeId h) const {
    return is_boundary(h) || (halfedge_flags_[h.idx()] & kEdgeFeature) != 0;
  }
  /// Whether v lies on such a curve: on the boundary or on a feature (kVertexFeature).
  [[nodiscard]] bool on_curve(VertexId v) const {
    return is_boundary(v) || (vertex_flags_[v.idx()] & kVertexFeature) != 0;
  }
  /// A vertex with no face (only possible transiently or after compaction from bad input).
  [[nodiscard]] bool is_isolated(VertexId v) const { return !halfedge(v).valid(); }
  [[nodiscard]] const Vec3& position(VertexId v) const { return position_[v.idx()]; }
  [[nodiscard]] Vec3& position(VertexId v) { return position_[v.idx()]; }
  [[nodiscard]] std::span<const Vec3> positions() const { return position_; }
  [[nodiscard]] std::span<Vec3> positions() { return position_; }
  /// Number of edges at v. O(valence).
  [[nodiscard]] int valence(VertexId v) const;

  // ---- flags -----------------------------------------------------------------------------------------------
  [[nodiscard]] bool is_deleted(VertexId v) const { return (vertex_flags_[v.idx()] & kVertexDeleted) != 0; }
  [[nodiscard]] bool is_deleted(FaceId f) const { return (face_flags_[f.idx()] & kFaceDeleted) != 0; }
  [[nodiscard]] bool is_deleted(HalfedgeId h) const { return is_deleted(face(h)); }
  [[nodiscard]] std::uint8_t vertex_flags(VertexId v) const { return vertex_flags_[v.idx()]; }
  [[nodiscard]] std::uint8_t face_flags(FaceId f) const { return face_flags_[f.idx()]; }
  [[nodiscard]] std::uint8_t halfedge_flags(HalfedgeId h) const { return halfedge_flags_[h.idx()]; }
  void set_vertex_flags(VertexId v, std::uint8_t flags) { vertex_flags_[v.idx()] = flags; }
  /// Sets the flags of both halfedges of h's edge.
  void set_edge_flags(HalfedgeId h, std::uint8_t flags);

  // ---- circulators (templates, so hot loops inline) ----------------------------------------------------------
  /// Calls fn(h) for every outgoing halfedge of v, counter-clockwise, starting at halfedge(v).
  /// fn may return void, or bool (false stops the walk).
  template <class Fn>
  void for_each_outgoing(VertexId v, Fn&& fn) const;
  /// Calls fn(u) for every neighbour u of v (each once), counter-clockwise.
  template <class Fn>
  void for_each_neighbor(VertexId v, Fn&& fn) const;
  /// Calls fn(f) for every face around v, counter-clockwise.
  template <class Fn>
  void for_each_face(VertexId v, Fn&& fn) const;

  /// The halfedge from a to b, or invalid. O(valence(a)).
  [[nodiscard]] HalfedgeId find_halfedge(VertexId a, VertexId b) const;
  /// A halfedge between a and b in either direction (a boundary edge has only one), or invalid.
  [[nodiscard]] HalfedgeId find_edge(VertexId a, VertexId b) const;

  // ---- raw access for bulk algorithms (BVH sharing, I/O, compaction) --------------------------------------
  [[nodiscard]] std::span<const std::uint32_t> corner_vertices() const { return corner_vertex_; }
  [[nodiscard]] std::span<const std::uint32_t> opposites() const { return opposite_; }
  [[nodiscard]] std::span<const std::uint32_t> vertex_halfedges() const { return vertex_halfedge_; }

  // ---- low-level mutation (used by engine/mesh/build and engine/ops; they keep the invariants) ----------
  /// Appends n vertices (isolated, at the origin, flags 0); returns the first new id. Not thread-safe.
  VertexId add_vertices(std::uint32_t n);
  /// Appends n face slots (all corners invalid, not deleted); returns the first new id. Not thread-safe.
  FaceId add_faces(std::uint32_t n);
  /// Sets the corners of f. Does not touch opposites or vertex halfedges.
  void set_face_vertices(FaceId f, VertexId a, VertexId b, VertexId c) {
    std::uint32_t* p = &corner_vertex_[3 * f.idx()];
    p[0] = a.idx();
    p[1] = b.idx();
    p[2] = c.idx();
  }
  void set_from_vertex(HalfedgeId h, VertexId v) { corner_vertex_[h.idx()] = v.idx(); }
  /// Links h and o as twins (either may be invalid, which unlinks the other one).
  void link_opposite(HalfedgeId h, HalfedgeId o) {
    if (h.valid()) opposite_[h.idx()] = o.idx();
    if (o.valid()) opposite_[o.idx()] = h.idx();
  }
  void set_halfedge(VertexId v, HalfedgeId h) { vertex_halfedge_[v.idx()] = h.idx(); }
  void set_halfedge_flags(HalfedgeId h, std::uint8_t flags) { halfedge_flags_[h.idx()] = flags; }
  /// Makes halfedge(v) the boundary halfedge of v if v has one (rotating clockwise from the current one).
  /// halfedge(v) must be a live outgoing halfedge of v. O(valence).
  void adjust_outgoing_halfedge(VertexId v);
  /// Marks a vertex dead. Atomic-free: callers of disjoint footprints may run concurrently, and the live
  /// count is corrected by the caller with account_deleted() after a parallel phase.
  void mark_deleted(VertexId v) { vertex_flags_[v.idx()] |= kVertexDeleted; }
  void mark_deleted(FaceId f) { face_flags_[f.idx()] |= kFaceDeleted; }
  /// Adds to the dead-element counters (see mark_deleted).
  void account_deleted(std::uint32_t vertices, std::uint32_t faces) {
    deleted_vertices_ += vertices;
    deleted_faces_ += faces;
  }
  /// Marks and counts in one go (serial callers).
  void delete_vertex(VertexId v) {
    mark_deleted(v);
    ++deleted_vertices_;
  }
  void delete_face(FaceId f) {
    mark_deleted(f);
    ++deleted_faces_;
  }

  /// Removes deleted vertices and faces, keeping the order of the survivors (stable), and remaps every
  /// relation. Returns the old-to-new maps. O(V + F), parallel. Invalidates all ids.
  CompactionMaps compact();

  /// Keeps only the listed elements, renumbered in list order: new vertex i is old vertex vertex_old[i], new
  /// face j is old face face_old[j]. The lists must hold every live element once and no deleted one (live
  /// faces only reference live vertices and faces, so every relation stays valid). vertex_new is the
  /// inverse of vertex_old (one entry per vertex slot, kInvalidIndex for deleted ones); face_new, the
  /// inverse of face_old, is built here when not given. Remaps every relation. O(V + F), parallel; each
  /// array is rebuilt out of place, one at a time. Invalidates all ids. compact() and reorder_morton() are
  /// built on it.
  void gather(const std::vector<std::uint32_t>& vertex_old, const std::vector<std::uint32_t>& face_old,
              const std::vector<std::uint32_t>& vertex_new, const std::vector<std::uint32_t>* face_new = nullptr);

  /// Reserves storage for at least the given numbers of vertices and faces.
  void reserve(std::uint32_t vertices, std::uint32_t faces);

  /// Bytes held by the mesh arrays (capacity, not size).
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  PodVector<std::uint32_t> corner_vertex_;
  PodVector<std::uint32_t> opposite_;
  PodVector<std::uint8_t> halfedge_flags_;
  PodVector<std::uint8_t> face_flags_;
  PodVector<std::uint32_t> vertex_halfedge_;
  PodVector<Vec3> position_;
  PodVector<std::uint8_t> vertex_flags_;
  std::uint32_t deleted_vertices_ = 0;
  std::uint32_t deleted_faces_ = 0;
};

// ---- template implementations ------------------------------------------------------------------------------

namespace detail {
template <class Fn, class Arg>
bool call_continue(Fn& fn, Arg arg) {
  if constexpr (std::is_same_v<decltype(fn(arg)), bool>) {
    return fn(arg);
  } else {
    fn(arg);
    return true;
  }
}
}  // namespace detail

template <class Fn>
void Mesh::for_each_outgoing(VertexId v, Fn&& fn) const {
  const HalfedgeId start = halfedge(v);
  if (!start.valid()) return;
  HalfedgeId h = start;
  do {
    if (!detail::call_continue(fn, h)) return;
    h = ccw_rotated(h);
  } while (h.valid() && h != start);
}

template <class Fn>
void Mesh::for_each_neighbor(VertexId v, Fn&& fn) const {
  const HalfedgeId start = halfedge(v);
  if (!start.valid()) return;
  HalfedgeId h = start;
  while (true) {
    if (!detail::call_continue(fn, to_vertex(h))) return;
    const HalfedgeId in = prev(h);
    const HalfedgeId nh = opposite(in);
    if (!nh.valid()) {  // boundary: the last neighbour is the start of the incoming boundary halfedge
      detail::call_continue(fn, from_vertex(in));
      return;
    }
    if (nh == start) return;
    h = nh;
  }
}

template <class Fn>
void Mesh::for_each_face(VertexId v, Fn&& fn) const {
  for_each_outgoing(v, [&](HalfedgeId h) { return detail::call_continue(fn, face(h)); });
}

}  // namespace evenmesh
