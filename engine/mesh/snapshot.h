#pragma once
// A compact copy of a mesh that is kept but not worked on (the remesher's best iteration, the input it
// must return to at the end).
// Design: docs/architecture.md, "Snapshots".

#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace evenmesh {

/// The live vertices and faces of a mesh, compacted: positions and corners as one immutable TriangleSoup
/// held by shared pointer (copying a snapshot shares it, and a reference surface can be built on it without a
/// copy of its own: TriangleBvh(soup)), and only the non-zero flags. Restoring rebuilds the twins, so it
/// costs about one build_mesh(). Re-entrant; a snapshot is immutable after construction.
class MeshSnapshot {
 public:
  MeshSnapshot() = default;
  /// Copies the live vertices and faces of `mesh` (a valid oriented 2-manifold, tombstones allowed) in
  /// their order, skipping deleted elements. O(V + F), parallel.
  explicit MeshSnapshot(const Mesh& mesh);

  /// The mesh again: the same live vertices and faces in the same order (so ids are those of
  /// `mesh.compact()`), the same corners, positions and flags. Twins and vertex halfedges are rebuilt, so
  /// the starting halfedge of a vertex's rotation may differ from the original's.
  [[nodiscard]] Mesh restore() const;

  [[nodiscard]] bool empty() const { return !soup_ || soup_->triangles.empty(); }
  [[nodiscard]] std::size_t num_vertices() const { return soup_ ? soup_->positions.size() : 0; }
  [[nodiscard]] std::size_t num_faces() const { return soup_ ? soup_->triangles.size() : 0; }
  /// The live positions and corners (vertex i, face j = the i-th live vertex and j-th live face of the
  /// source), shared; null for a default-constructed snapshot.
  [[nodiscard]] const std::shared_ptr<const TriangleSoup>& soup() const { return soup_; }
  /// The flags of the live halfedges, 3 per face in face order (halfedge 3j + i of face j); empty when
  /// every flag is 0.
  [[nodiscard]] std::span<const std::uint8_t> halfedge_flags() const { return halfedge_flags_; }
  /// Bytes of the snapshot's arrays, the shared soup included.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  std::shared_ptr<const TriangleSoup> soup_;
  std::vector<std::uint8_t> vertex_flags_;    // empty when every flag is 0
  std::vector<std::uint8_t> halfedge_flags_;  // 3 per face; empty when every flag is 0
};

}  // namespace evenmesh
