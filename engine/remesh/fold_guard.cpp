// The fold guard: moves that fold an edge are undone (engine/remesh/fold_guard.h).
#include "engine/remesh/fold_guard.h"

#include "engine/core/parallel.h"
#include "engine/geometry/triangle.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace evenmesh {

namespace {

/// The (unnormalised) normal of face f with its corners at positions p.
Vec3 face_normal(std::span<const Vec3> p, const Mesh& mesh, FaceId f) {
  return area_vector2(p[mesh.face_vertex(f, 0).idx()], p[mesh.face_vertex(f, 1).idx()],
                      p[mesh.face_vertex(f, 2).idx()]);
}

class FoldGuard {
 public:
  FoldGuard(Mesh& mesh, std::span<const Vec3> before, double cos_max)
      : mesh_(mesh), before_(before), cos_max_(cos_max) {}

  /// Whether the edge of interior halfedge h is folded now and was not before the moves.
  [[nodiscard]] bool newly_folded(HalfedgeId h, const Vec3& n_now, const Vec3& other_now) const {
    if (!turns_more(n_now, other_now, cos_max_)) return false;
    const FaceId f = Mesh::face(h), g = Mesh::face(mesh_.opposite(h));
    return !turns_more(face_normal(before_, mesh_, f), face_normal(before_, mesh_, g), cos_max_);
  }

  /// A feature edge is a crease by definition: its faces may turn by any angle (on a 90-degree crease, the
  /// rounding alone takes the angle back and forth across the guard's 90).
  [[nodiscard]] bool is_crease(HalfedgeId h) const { return (mesh_.halfedge_flags(h) & kEdgeFeature) != 0; }

  /// Appends the moved corners of both faces of h.
  void push_moved_corners(HalfedgeId h, std::vector<std::uint32_t>& out) const {
    const std::span<const Vec3> now = mesh_.positions();
    for (const FaceId f : {Mesh::face(h), Mesh::face(mesh_.opposite(h))})
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = mesh_.face_vertex(f, k).idx();
        if (now[v] != before_[v]) out.push_back(v);
      }
  }

  /// First round: every interior edge (each face's normal is computed for each of its edges rather than
  /// stored: an array of them would be the largest allocation of the iteration on a large mesh).
  std::vector<std::uint32_t> scan_all() {
    const std::span<const Vec3> now = mesh_.positions();
    for (auto& f : found_) f.clear();
    parallel_for_chunks(std::uint32_t(0), mesh_.halfedge_capacity(), [&](std::uint32_t begin, std::uint32_t end) {
      std::vector<std::uint32_t>& out = found_.local();
      for (std::uint32_t hi = begin; hi < end; ++hi) {
        const HalfedgeId h(hi);
        if (mesh_.is_deleted(h) || mesh_.is_boundary(h) || !mesh_.is_edge_representative(h) || is_crease(h)) continue;
        if (newly_folded(h, face_normal(now, mesh_, Mesh::face(h)),
                         face_normal(now, mesh_, Mesh::face(mesh_.opposite(h)))))
          push_moved_corners(h, out);
      }
    });
    return collect();
  }

  /// Later rounds: only the edges of the faces around the vertices restored last (nothing else changed).
  std::vector<std::uint32_t> scan_around(const std::vector<std::uint32_t>& restored) {
    const std::span<const Vec3> now = mesh_.positions();
    for (auto& f : found_) f.clear();
    parallel_for_chunks(std::size_t(0), restored.size(), [&](std::size_t begin, std::size_t end) {
      std::vector<std::uint32_t>& out = found_.local();
      for (std::size_t i = begin; i < end; ++i)
        mesh_.for_each_face(VertexId(restored[i]), [&](FaceId f) {
          const Vec3 n = face_normal(now, mesh_, f);
          for (int k = 0; k < 3; ++k) {
            const HalfedgeId h = Mesh::halfedge(f, k);
            if (mesh_.is_boundary(h) || is_crease(h)) continue;
            if (newly_folded(h, n, face_normal(now, mesh_, Mesh::face(mesh_.opposite(h))))) push_moved_corners(h, out);
          }
          return true;
        });
    });
    return collect();
  }

 private:
  std::vector<std::uint32_t> collect() {
    std::vector<std::uint32_t> back;
    for (const auto& f : found_) back.insert(back.end(), f.begin(), f.end());
    std::sort(back.begin(), back.end());
    back.erase(std::unique(back.begin(), back.end()), back.end());
    return back;
  }

  Mesh& mesh_;
  std::span<const Vec3> before_;
  double cos_max_;
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> found_;
};

}  // namespace

std::size_t undo_folding_moves(Mesh& mesh, std::span<const Vec3> before, double max_turn_deg, int max_rounds,
                               const std::function<void(std::uint32_t)>& on_restore) {
  FoldGuard guard(mesh, before, std::cos(max_turn_deg * std::numbers::pi / 180));
  std::size_t restored = 0;
  std::vector<std::uint32_t> back;
  for (int round = 0; round < max_rounds; ++round) {
    back = round == 0 ? guard.scan_all() : guard.scan_around(back);
    if (back.empty()) break;
    for (const std::uint32_t v : back) {
      mesh.positions()[v] = before[v];
      if (on_restore) on_restore(v);
    }
    restored += back.size();
  }
  return restored;
}

}  // namespace evenmesh
