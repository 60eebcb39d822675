#include "engine/mesh/adjacency.h"

#include "engine/core/parallel.h"

namespace evenmesh {

void VertexAdjacency::build(const Mesh& mesh) {
  const std::uint32_t nv = mesh.vertex_capacity();
  offsets_.assign(std::size_t(nv) + 1, 0);
  parallel_for(
      std::uint32_t(0), nv,
      [&](std::uint32_t v) {
        if (!mesh.is_deleted(VertexId(v))) offsets_[v + 1] = std::uint32_t(mesh.valence(VertexId(v)));
      },
      8192);
  for (std::uint32_t v = 0; v < nv; ++v) offsets_[v + 1] += offsets_[v];
  neighbors_.resize(offsets_[nv]);
  parallel_for(
      std::uint32_t(0), nv,
      [&](std::uint32_t v) {
        if (mesh.is_deleted(VertexId(v))) return;
        std::uint32_t k = offsets_[v];
        mesh.for_each_neighbor(VertexId(v), [&](VertexId u) { neighbors_[k++] = u; });
      },
      8192);
}

}  // namespace evenmesh
