// The fold guard: moves that fold an edge are undone (engine/remesh/fold_guard.h).
#include "engine/remesh/fold_guard.h"

#include "engine/core/parallel.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace evenmesh {

namespace {

Vec3 face_normal(std::span<const Vec3> p, const Mesh& mesh, FaceId f) {
  const Vec3& a = p[mesh.face_vertex(f, 0).idx()];
  return (p[mesh.face_vertex(f, 1).idx()] - a).cross(p[mesh.face_vertex(f, 2).idx()] - a);
}

/// Whether the faces of h and of its opposite turn by more than the angle whose cosine is cos_max: their
/// normals' cosine below it (a degenerate face, with no normal, counts as folded).
bool folded(std::span<const Vec3> p, const Mesh& mesh, HalfedgeId h, double cos_max) {
  const Vec3 n1 = face_normal(p, mesh, Mesh::face(h));
  const Vec3 n2 = face_normal(p, mesh, Mesh::face(mesh.opposite(h)));
  const double norms = std::sqrt(n1.squaredNorm() * n2.squaredNorm());
  if (!(norms > 0)) return true;
  return n1.dot(n2) < cos_max * norms;
}

}  // namespace

std::size_t undo_folding_moves(Mesh& mesh, std::span<const Vec3> before, double max_turn_deg, int max_rounds,
                               const std::function<void(std::uint32_t)>& on_restore) {
  const double cos_max = std::cos(max_turn_deg * std::numbers::pi / 180);
  const std::uint32_t nh = mesh.halfedge_capacity();
  // The edges folded before the moves are left alone: the guard only keeps the moves from adding folds.
  std::vector<std::uint8_t> folded_before(nh, 0);
  parallel_for_chunks(std::uint32_t(0), nh, [&](std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t hi = begin; hi < end; ++hi) {
      const HalfedgeId h(hi);
      if (mesh.is_deleted(h) || mesh.is_boundary(h) || !mesh.is_edge_representative(h)) continue;
      folded_before[hi] = folded(before, mesh, h, cos_max);
    }
  });
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> found;
  std::size_t restored = 0;
  for (int round = 0; round < max_rounds; ++round) {
    for (auto& f : found) f.clear();
    const std::span<const Vec3> now = mesh.positions();
    parallel_for_chunks(std::uint32_t(0), nh, [&](std::uint32_t begin, std::uint32_t end) {
      std::vector<std::uint32_t>& out = found.local();
      for (std::uint32_t hi = begin; hi < end; ++hi) {
        const HalfedgeId h(hi);
        if (mesh.is_deleted(h) || mesh.is_boundary(h) || !mesh.is_edge_representative(h) || folded_before[hi])
          continue;
        if (!folded(now, mesh, h, cos_max)) continue;
        for (const FaceId f : {Mesh::face(h), Mesh::face(mesh.opposite(h))})
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.face_vertex(f, k).idx();
            if (now[v] != before[v]) out.push_back(v);
          }
      }
    });
    std::vector<std::uint32_t> back;
    for (const auto& f : found) back.insert(back.end(), f.begin(), f.end());
    if (back.empty()) break;
    std::sort(back.begin(), back.end());
    back.erase(std::unique(back.begin(), back.end()), back.end());
    for (const std::uint32_t v : back) {
      mesh.positions()[v] = before[v];
      if (on_restore) on_restore(v);
    }
    restored += back.size();
  }
  return restored;
}

}  // namespace evenmesh
