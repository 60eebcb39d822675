#include "engine/mesh/reorder.h"

#include "engine/core/error.h"
#include "engine/core/morton.h"
#include "engine/core/parallel.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <limits>

namespace evenmesh {

std::vector<std::uint32_t> reorder_morton(Mesh& mesh) {
  std::vector<std::uint32_t> live = parallel_filter(std::uint32_t(0), mesh.vertex_capacity(),
                                                    [&](std::uint32_t v) { return !mesh.is_deleted(VertexId(v)); });
  const auto nv = std::uint32_t(live.size());
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t v : live) {
    lo = lo.cwiseMin(mesh.position(VertexId(v)));
    hi = hi.cwiseMax(mesh.position(VertexId(v)));
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
  const double scale = double((1u << 21) - 1) / extent;
  struct Key {
    std::uint64_t code;
    std::uint32_t index;
  };
  std::vector<Key> keys(nv);
  parallel_for(
      std::uint32_t(0), nv,
      [&](std::uint32_t i) {
        const std::uint32_t v = live[i];
        const Vec3 q = (mesh.position(VertexId(v)) - lo) * scale;
        const auto c = [](double x) { return std::uint64_t(std::clamp(x, 0.0, double((1u << 21) - 1))); };
        keys[i] = {morton_spread21(c(q.x())) | morton_spread21(c(q.y())) << 1 | morton_spread21(c(q.z())) << 2, v};
      },
      8192);
  live = {};  // the keys carry the ids; everything freed here lowers the peak at the gather
  tbb::parallel_sort(keys.begin(), keys.end(),
                     [](const Key& a, const Key& b) { return a.code != b.code ? a.code < b.code : a.index < b.index; });
  std::vector<std::uint32_t> vertex_new(mesh.vertex_capacity(), kInvalidIndex), vertex_old(nv);
  for (std::uint32_t i = 0; i < nv; ++i) {
    vertex_old[i] = keys[i].index;
    vertex_new[keys[i].index] = i;
  }
  keys = {};

  // Faces by their smallest new vertex index: a counting sort, stable in the old face order.
  const std::uint32_t nf = mesh.face_capacity();
  std::vector<std::uint32_t> face_key(nf, kInvalidIndex), count(std::size_t(nv) + 1, 0);
  parallel_for(
      std::uint32_t(0), nf,
      [&](std::uint32_t f) {
        if (mesh.is_deleted(FaceId(f))) return;
        std::uint32_t k = nv;
        for (int i = 0; i < 3; ++i) k = std::min(k, vertex_new[mesh.face_vertex(FaceId(f), i).idx()]);
        face_key[f] = k;
      },
      8192);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (face_key[f] != kInvalidIndex) ++count[face_key[f] + 1];
  for (std::uint32_t i = 0; i < nv; ++i) count[i + 1] += count[i];
  std::vector<std::uint32_t> face_old(count[nv]);
  for (std::uint32_t f = 0; f < nf; ++f)
    if (face_key[f] != kInvalidIndex) face_old[count[face_key[f]]++] = f;
  face_key = {};  // freed before the gather, which is where the reorder's peak memory is
  count = {};
  mesh.gather(vertex_old, face_old, vertex_new);
  return vertex_new;
}

}  // namespace evenmesh
