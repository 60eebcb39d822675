#pragma once
// Vertex adjacency as compressed rows: the neighbours of every vertex in one contiguous array, in the order
// Mesh::for_each_neighbor visits them. Built once when a pass walks many rings of a fixed topology (the
// k-ring filter): reading a contiguous row is several times cheaper than rotating around the vertex.

#include "engine/mesh/mesh.h"

#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

class VertexAdjacency {
 public:
  /// Builds the rows of every vertex slot (empty rows for deleted or isolated vertices). Parallel
  /// (count, scan, fill); deterministic. Invalidated by any topological change of the mesh.
  void build(const Mesh& mesh);

  [[nodiscard]] std::span<const VertexId> neighbors(VertexId v) const {
    return {neighbors_.data() + offsets_[v.idx()], neighbors_.data() + offsets_[v.idx() + 1]};
  }
  [[nodiscard]] std::size_t num_vertices() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }

 private:
  std::vector<std::uint32_t> offsets_;
  std::vector<VertexId> neighbors_;
};

}  // namespace evenmesh
