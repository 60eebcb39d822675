// Self-intersections around a local change (engine/remesh/local_intersections.h).
#include "engine/remesh/local_intersections.h"

#include "engine/geometry/self_intersection.h"

#include <algorithm>

namespace evenmesh {

namespace {

struct Box {
  Vec3 lo, hi;
};

Box box_of(const std::array<Vec3, 3>& c) {
  return {c[0].cwiseMin(c[1]).cwiseMin(c[2]), c[0].cwiseMax(c[1]).cwiseMax(c[2])};
}

bool overlap(const Box& a, const Box& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

LocalFace face_now(const Mesh& mesh, FaceId f) {
  LocalFace out;
  for (int k = 0; k < 3; ++k) {
    const VertexId v = mesh.face_vertex(f, k);
    out.ids[std::size_t(k)] = v.idx();
    out.corners[std::size_t(k)] = mesh.position(v);
  }
  return out;
}

bool degenerate(const LocalFace& f) { return is_degenerate_triangle(f.corners[0], f.corners[1], f.corners[2]); }

/// Pairs among `a`, and between `a` and `b` (degenerate faces of `a` count once and take no part in pairs;
/// those of `b` are skipped, as the global count would report them on their own).
int count_pairs(const std::vector<LocalFace>& a, const std::vector<LocalFace>& b) {
  std::vector<Box> box_a(a.size()), box_b(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) box_a[i] = box_of(a[i].corners);
  for (std::size_t i = 0; i < b.size(); ++i) box_b[i] = box_of(b[i].corners);
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (degenerate(a[i])) {
      ++n;
      continue;
    }
    for (std::size_t j = i + 1; j < a.size(); ++j)
      if (overlap(box_a[i], box_a[j]) && !degenerate(a[j]) &&
          faces_intersect(a[i].corners, a[i].ids, a[j].corners, a[j].ids))
        ++n;
    for (std::size_t j = 0; j < b.size(); ++j)
      if (overlap(box_a[i], box_b[j]) && !degenerate(b[j]) &&
          faces_intersect(a[i].corners, a[i].ids, b[j].corners, b[j].ids))
        ++n;
  }
  return n;
}

}  // namespace

void LocalIntersections::gather(const Mesh& mesh, std::span<const VertexId> seeds) {
  vertex_marks_.reserve(mesh.vertex_capacity());
  face_marks_.reserve(mesh.face_capacity());
  vertex_marks_.clear();
  face_marks_.clear();
  vertices_.clear();
  faces_.clear();
  for (VertexId s : seeds)
    if (s.valid() && !mesh.is_deleted(s) && vertex_marks_.insert(s)) vertices_.push_back(s);
  std::size_t begin = 0;
  for (int ring = 0; ring < rings_; ++ring) {
    const std::size_t end = vertices_.size();
    for (std::size_t i = begin; i < end; ++i)
      mesh.for_each_neighbor(vertices_[i], [&](VertexId u) {
        if (vertex_marks_.insert(u)) vertices_.push_back(u);
      });
    begin = end;
  }
  for (VertexId v : vertices_)
    mesh.for_each_face(v, [&](FaceId f) {
      if (face_marks_.insert(f)) faces_.push_back(f);
      return true;
    });
  std::sort(faces_.begin(), faces_.end());
}

std::vector<LocalFace> LocalIntersections::faces_around(const Mesh& mesh, std::span<const VertexId> seeds) {
  gather(mesh, seeds);
  return faces_now(mesh, faces_);
}

int LocalIntersections::count_among(const std::vector<LocalFace>& faces) { return count_pairs(faces, {}); }

std::vector<LocalFace> LocalIntersections::others(const Mesh& mesh, std::span<const FaceId> replaced) const {
  std::vector<FaceId> kept;
  kept.reserve(faces_.size());
  for (FaceId f : faces_)
    if (std::find(replaced.begin(), replaced.end(), f) == replaced.end()) kept.push_back(f);
  return faces_now(mesh, kept);
}

int LocalIntersections::count_replacement(const Mesh& mesh, std::span<const VertexId> seeds,
                                          std::span<const FaceId> replaced, std::span<const LocalFace> added) {
  gather(mesh, seeds);
  return count_pairs(std::vector<LocalFace>(added.begin(), added.end()), others(mesh, replaced));
}

bool LocalIntersections::move_adds(const Mesh& mesh, VertexId v, const Vec3& from, const Vec3& to) {
  const std::array seeds{v};
  const std::vector<FaceId> star = faces_at(mesh, seeds);
  std::vector<LocalFace> before = faces_now(mesh, star), after = before;
  for (std::size_t j = 0; j < before.size(); ++j)
    for (std::size_t k = 0; k < 3; ++k)
      if (before[j].ids[k] == v.idx()) {
        before[j].corners[k] = from;
        after[j].corners[k] = to;
      }
  return replacement_adds(mesh, seeds, star, before, after);
}

bool LocalIntersections::replacement_adds(const Mesh& mesh, std::span<const VertexId> seeds,
                                          std::span<const FaceId> replaced, std::span<const LocalFace> before,
                                          std::span<const LocalFace> after) {
  gather(mesh, seeds);
  const std::vector<LocalFace> rest = others(mesh, replaced);
  const int crossings = count_pairs(std::vector<LocalFace>(after.begin(), after.end()), rest);
  return crossings > 0 && crossings > count_pairs(std::vector<LocalFace>(before.begin(), before.end()), rest);
}

std::vector<FaceId> LocalIntersections::faces_at(const Mesh& mesh, std::span<const VertexId> vertices) {
  std::vector<FaceId> out;
  for (VertexId v : vertices)
    mesh.for_each_face(v, [&](FaceId f) {
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
      return true;
    });
  return out;
}

std::vector<LocalFace> LocalIntersections::faces_now(const Mesh& mesh, std::span<const FaceId> faces) {
  std::vector<LocalFace> out;
  out.reserve(faces.size());
  for (FaceId f : faces) out.push_back(face_now(mesh, f));
  return out;
}

std::vector<std::uint32_t> moved_corners_of_new_pairs(const Mesh& mesh, std::span<const Vec3> before,
                                                      std::span<const FacePair> pairs) {
  const auto corners = [&](FaceId f) {
    return Triangle{mesh.face_vertex(f, 0).idx(), mesh.face_vertex(f, 1).idx(), mesh.face_vertex(f, 2).idx()};
  };
  const auto moved = [&](std::uint32_t v) { return mesh.position(VertexId(v)) != before[v]; };
  std::vector<std::uint32_t> back;
  for (const FacePair& pair : pairs) {
    const Triangle a = corners(pair.first), b = corners(pair.second);
    const bool any = std::any_of(a.begin(), a.end(), moved) || std::any_of(b.begin(), b.end(), moved);
    if (!any || is_listed_pair(before, a, b, pair.first == pair.second)) continue;
    for (const Triangle& t : {a, b})
      for (const std::uint32_t v : t)
        if (moved(v)) back.push_back(v);
  }
  std::sort(back.begin(), back.end());
  back.erase(std::unique(back.begin(), back.end()), back.end());
  return back;
}

std::size_t revert_new_crossings(Mesh& mesh, std::span<const Vec3> before) {
  // Nothing moved, nothing to count: a whole-mesh count costs about a pass over the faces with a BVH.
  const std::size_t n = std::min<std::size_t>(before.size(), mesh.vertex_capacity());
  bool moved = false;
  for (std::uint32_t v = 0; v < n && !moved; ++v)
    moved = !mesh.is_deleted(VertexId(v)) && mesh.position(VertexId(v)) != before[v];
  if (!moved) return 0;
  std::size_t undone = 0;
  for (;;) {
    const std::vector<std::uint32_t> back =
        moved_corners_of_new_pairs(mesh, before, find_self_intersections(mesh).pairs);
    if (back.empty()) return undone;
    for (const std::uint32_t v : back) mesh.position(VertexId(v)) = before[v];
    undone += back.size();
  }
}

}  // namespace evenmesh
