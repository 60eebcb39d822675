#include "engine/remesh/untangle.h"

#include "engine/geometry/normals.h"
#include "engine/geometry/self_intersection.h"
#include "engine/geometry/triangle.h"
#include "engine/ops/collapse.h"
#include "engine/ops/flip.h"
#include "engine/mesh/topology.h"
#include "engine/remesh/projection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace evenmesh {
namespace {

struct StarFace {
  std::array<Vec3, 3> corners;
  std::array<VertexId, 3> ids;
};

class Untangler {
 public:
  Untangler(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax)
      : mesh_(mesh), reference_(reference), emin_(emin), emax_(emax) {}

  /// One round; returns whether anything changed. `pairs` are the mesh's intersecting pairs.
  bool round(const std::vector<FacePair>& pairs, UntangleStats& stats) {
    const SelfIntersectionIndex index(mesh_);
    std::vector<std::uint32_t> candidates;
    for (const FacePair& p : pairs)
      for (FaceId f : {p.first, p.second})
        for (int k = 0; k < 3; ++k) candidates.push_back(mesh_.face_vertex(f, k).idx());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    dirty_.assign(mesh_.vertex_capacity(), 0);
    bool changed = false;
    for (std::uint32_t vi : candidates) {
      const VertexId v(vi);
      if (dirty_[vi] || mesh_.is_deleted(v)) continue;
      if (try_move(index, v) || (crease_vertex(v) && try_move(index, v, /*off_curve=*/true))) {
        ++stats.moves;
        mark_dirty(v);
        changed = true;
      } else if (try_flips(index, v)) {
        ++stats.flips;
        mark_dirty(v);
        changed = true;
      } else if (const VertexId u = try_collapses(index, v); u.valid()) {
        ++stats.collapses;
        mark_dirty(u);
        changed = true;
      }
    }
    return changed;
  }

 private:
  /// Vertices whose faces the round's index no longer describes: v and its neighbours (and theirs, whose
  /// faces share the moved corner's neighbours' edges).
  void mark_dirty(VertexId v) {
    dirty_[v.idx()] = 1;
    mesh_.for_each_neighbor(v, [&](VertexId u) {
      dirty_[u.idx()] = 1;
      mesh_.for_each_neighbor(u, [&](VertexId w) { dirty_[w.idx()] = 1; });
    });
  }

  /// Intersections of the given faces with the indexed mesh (minus `ignored`) and with each other.
  int count(const SelfIntersectionIndex& index, const std::vector<StarFace>& faces,
            std::span<const FaceId> ignored) const {
    int n = 0;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const StarFace& a = faces[i];
      if (is_degenerate_triangle(a.corners[0], a.corners[1], a.corners[2])) {
        ++n;
        continue;
      }
      n += int(index.intersecting_faces(a.corners, a.ids, ignored).size());
      for (std::size_t j = i + 1; j < faces.size(); ++j) {
        const StarFace& b = faces[j];
        if (is_degenerate_triangle(b.corners[0], b.corners[1], b.corners[2])) continue;
        const Triangle ta{a.ids[0].idx(), a.ids[1].idx(), a.ids[2].idx()};
        const Triangle tb{b.ids[0].idx(), b.ids[1].idx(), b.ids[2].idx()};
        if (faces_intersect(a.corners, ta, b.corners, tb)) ++n;
      }
    }
    return n;
  }

  /// The faces around v with v at position p.
  void star(VertexId v, const Vec3& p, std::vector<StarFace>& out, std::vector<FaceId>& ids) const {
    out.clear();
    ids.clear();
    mesh_.for_each_face(v, [&](FaceId f) {
      StarFace s;
      for (int k = 0; k < 3; ++k) {
        s.ids[k] = mesh_.face_vertex(f, k);
        s.corners[k] = s.ids[k] == v ? p : mesh_.position(s.ids[k]);
      }
      out.push_back(s);
      ids.push_back(f);
    });
  }

  /// A vertex of a feature curve off the boundary. Where moves along its curve leave it crossing, it may
  /// leave the curve for a point of the surface: a crease drawn a little off the input's is better than a
  /// surface crossing itself (bench/README.md, "Crossing guard on the region solves").
  [[nodiscard]] bool crease_vertex(VertexId v) const { return mesh_.on_curve(v) && !mesh_.is_boundary(v); }

  [[nodiscard]] int bad_edges_at(VertexId v, const Vec3& p) const {
    int bad = 0;
    mesh_.for_each_neighbor(v, [&](VertexId u) {
      const double l = (mesh_.position(u) - p).norm();
      if (l < emin_ || l > emax_) ++bad;
    });
    return bad;
  }

  /// Whether the faces around v agree in orientation at the new position: each one's normal has a positive
  /// dot product with their sum (a folded star does not; comparing with the current normals instead would
  /// refuse exactly the moves that unfold a face).
  [[nodiscard]] static bool unfolded(const std::vector<StarFace>& faces) {
    Vec3 sum = Vec3::Zero();
    for (const StarFace& f : faces) sum += area_vector2(f.corners[0], f.corners[1], f.corners[2]);
    for (const StarFace& f : faces)
      if (!(area_vector2(f.corners[0], f.corners[1], f.corners[2]).dot(sum) > 0)) return false;
    return true;
  }

  /// v's two neighbours along its curve (boundary: its boundary neighbours; feature: its feature
  /// neighbours); false where the curve does not go on through v.
  [[nodiscard]] bool curve_neighbours(VertexId v, Vec3& a, Vec3& b) const {
    if (!mesh_.is_boundary(v)) {
      VertexId ends[2];
      if (feature_neighbors(mesh_, v, ends) != 2) return false;
      a = mesh_.position(ends[0]);
      b = mesh_.position(ends[1]);
      return true;
    }
    VertexId previous, next;
    boundary_neighbors(mesh_, v, previous, next);
    a = mesh_.position(previous);
    b = mesh_.position(next);
    return (b - a).squaredNorm() > 0;
  }

  /// Moves v to the candidate position whose faces intersect the least, if that is fewer than now (with
  /// off_curve, a crease vertex tries the interior vertex's positions instead of its curve's). An
  /// interior vertex tries the centroid of its neighbours (full, half and quarter step) and eight directions
  /// in its tangent plane at a quarter and half of emin, each projected onto the reference surface by the
  /// projection rule, then the centroid itself and a quarter and half of the way to each neighbour, each
  /// onto the closest point of the reference; a curve vertex (boundary or feature, not a corner) tries the
  /// middle of its two curve neighbours (full, half and quarter step) and steps along its curve, projected
  /// onto the reference's curves.
  bool try_move(const SelfIntersectionIndex& index, VertexId v, bool off_curve = false) {
    if (mesh_.is_isolated(v) || (mesh_.vertex_flags(v) & kVertexLocked)) return false;
    const bool curve = mesh_.on_curve(v) && !off_curve;
    Vec3 ends[2];
    if (curve && !curve_neighbours(v, ends[0], ends[1])) return false;
    const Vec3 p = mesh_.position(v);
    star(v, p, now_, now_ids_);
    const int before = count(index, now_, now_ids_);
    if (before == 0) return false;
    const int bad_before = bad_edges_at(v, p);
    const Vec3 normal = vertex_normal(mesh_, v, NormalWeighting::kAngle);
    std::vector<Vec3>& tries = tries_;
    tries.clear();
    tangent_tries_ = 0;
    if (curve) {
      const Vec3 tangent = (ends[1] - ends[0]).normalized(), middle = 0.5 * (ends[0] + ends[1]);
      for (double t : {1.0, 0.5, 0.25}) tries.push_back(p + t * (middle - p));
      for (double t : {0.125, 0.25, 0.5}) {
        tries.push_back(p + t * emin_ * tangent);
        tries.push_back(p - t * emin_ * tangent);
      }
    } else {
      Vec3 centroid = Vec3::Zero();
      int n = 0;
      mesh_.for_each_neighbor(v, [&](VertexId u) {
        centroid += mesh_.position(u);
        ++n;
      });
      Vec3 d = centroid / n - p;
      d -= d.dot(normal) * normal;
      for (double t : {1.0, 0.5, 0.25}) tries.push_back(p + t * d);
      const Vec3 axis = std::abs(normal.x()) <= std::abs(normal.y()) && std::abs(normal.x()) <= std::abs(normal.z())
                            ? Vec3::UnitX()
                        : std::abs(normal.y()) <= std::abs(normal.z()) ? Vec3::UnitY()
                                                                       : Vec3::UnitZ();
      const Vec3 e0 = normal.cross(axis).normalized(), e1 = normal.cross(e0);
      for (double r : {0.25, 0.5})
        for (int k = 0; k < 8; ++k) {
          const double a = k * std::numbers::pi / 4;
          tries.push_back(p + r * emin_ * (std::cos(a) * e0 + std::sin(a) * e1));
        }
      // Off the tangent plane, for a vertex whose normal is no plane's (at a crease, or folded): the
      // centroid itself, and a quarter and half of the way to each neighbour.
      tangent_tries_ = tries.size();
      tries.push_back(centroid / n);
      mesh_.for_each_neighbor(v, [&](VertexId u) {
        for (double t : {0.25, 0.5}) tries.push_back(p + t * (mesh_.position(u) - p));
      });
    }
    int best = before;
    Vec3 best_q = p;
    for (std::size_t i = 0; i < tries.size(); ++i) {
      Vec3 q = tries[i];
      if (curve) {
        if (reference_.boundary().num_segments() > 0) {
          const SegmentHit hit = reference_.boundary().closest_point(q);
          if (hit.valid() && hit.point.allFinite()) q = hit.point;
        }
      } else {
        // The tangent-plane tries by the projection rule (facing the normal); the others onto the closest
        // point, since their point is to leave the side the normal gives.
        const ClosestHit hit =
            i < tangent_tries_ ? reference_.project(q, normal, emax_) : reference_.triangles().closest_point(q);
        if (hit.valid() && hit.point.allFinite()) q = hit.point;
      }
      if (bad_edges_at(v, q) > bad_before) continue;
      star(v, q, moved_, moved_ids_);
      if (!unfolded(moved_)) continue;
      const int n = count(index, moved_, now_ids_);
      if (n < best) {
        best = n;
        best_q = q;
        if (n == 0) break;
      }
    }
    if (best >= before) return false;
    mesh_.position(v) = best_q;
    return true;
  }

  bool try_flips(const SelfIntersectionIndex& index, VertexId v) {
    bool flipped = false;
    std::vector<HalfedgeId> edges;
    mesh_.for_each_outgoing(v, [&](HalfedgeId h) { edges.push_back(h); });
    for (HalfedgeId h : edges) {
      if (mesh_.is_boundary(h) || !can_flip(mesh_, h) || !flip_keeps_geometry(mesh_, h, 0.0)) continue;
      const HalfedgeId o = mesh_.opposite(h);
      const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
      const VertexId c = mesh_.opposite_vertex(h), d = mesh_.opposite_vertex(o);
      const double len = (mesh_.position(c) - mesh_.position(d)).norm();
      if (len < emin_ || len > emax_) continue;
      const FaceId f0 = Mesh::face(h), f1 = Mesh::face(o);
      const auto face_of = [&](VertexId x, VertexId y, VertexId z) {
        return StarFace{{mesh_.position(x), mesh_.position(y), mesh_.position(z)}, {x, y, z}};
      };
      const std::vector<StarFace> old_faces{face_of(a, b, c), face_of(b, a, d)};
      const std::vector<StarFace> new_faces{face_of(c, d, b), face_of(d, c, a)};
      const std::array<FaceId, 2> ignored{f0, f1};
      if (count(index, new_faces, ignored) >= count(index, old_faces, ignored)) continue;
      flip_edge(mesh_, h);
      flipped = true;
      break;  // the star changed: the other edges are looked at next round
    }
    return flipped;
  }

  /// Collapses v into a neighbour u (u keeps its position, so nothing leaves the surface) when every edge
  /// that gains u as an end stays inside the interval, no face folds, and the faces around u afterwards
  /// intersect less than the faces around u and v before. Returns u, or an invalid id.
  VertexId try_collapses(const SelfIntersectionIndex& index, VertexId v) {
    if (mesh_.is_isolated(v) || mesh_.on_curve(v) || (mesh_.vertex_flags(v) & kVertexLocked)) return VertexId();
    std::vector<HalfedgeId> out;
    mesh_.for_each_outgoing(v, [&](HalfedgeId h) { out.push_back(h); });
    for (HalfedgeId h : out) {
      const VertexId u = mesh_.to_vertex(h);
      const Vec3 p = mesh_.position(u);
      if (!can_collapse(mesh_, h) || !collapse_keeps_geometry(mesh_, h, p, 0.0)) continue;
      bool inside = true;
      mesh_.for_each_neighbor(v, [&](VertexId w) {
        if (w == u) return true;
        const double l = (mesh_.position(w) - p).norm();
        inside = l >= emin_ && l <= emax_;
        return inside;
      });
      if (!inside) continue;
      // Before: the faces around u and v. After: u's faces without v, and v's faces without u with v as u.
      std::vector<StarFace> before, after;
      std::vector<FaceId> ignored;
      const auto add = [&](VertexId center, VertexId other) {
        mesh_.for_each_face(center, [&](FaceId f) {
          StarFace face;
          bool has_other = false;
          for (int k = 0; k < 3; ++k) {
            face.ids[k] = mesh_.face_vertex(f, k);
            face.corners[k] = mesh_.position(face.ids[k]);
            has_other |= face.ids[k] == other;
          }
          if (std::find(ignored.begin(), ignored.end(), f) == ignored.end()) {
            ignored.push_back(f);
            before.push_back(face);
          }
          if (has_other) return;  // removed by the collapse
          for (int k = 0; k < 3; ++k)
            if (face.ids[k] == v) {
              face.ids[k] = u;
              face.corners[k] = p;
            }
          after.push_back(face);
        });
      };
      add(u, v);
      add(v, u);
      if (count(index, after, ignored) >= count(index, before, ignored)) continue;
      collapse_edge(mesh_, h, p);
      return u;
    }
    return VertexId();
  }

  Mesh& mesh_;
  const ReferenceSurface& reference_;
  const double emin_, emax_;
  std::vector<std::uint8_t> dirty_;
  std::vector<StarFace> now_, moved_;
  std::vector<FaceId> now_ids_, moved_ids_;
  std::vector<Vec3> tries_;
  std::size_t tangent_tries_ = 0;  // tries_[0, tangent_tries_): in the tangent plane (interior vertices)
};

}  // namespace

UntangleStats untangle(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                       const UntangleOptions& options, const std::vector<FacePair>* pairs_now) {
  UntangleStats stats;
  SelfIntersections si;
  if (pairs_now) {
    si.pairs = *pairs_now;
    for (const FacePair& p : si.pairs) ++(p.first == p.second ? si.degenerate_faces : si.intersecting_pairs);
  } else {
    si = find_self_intersections(mesh);
  }
  stats.before = stats.after = si.count();
  if (!options.enabled) return stats;
  Untangler u(mesh, reference, emin, emax);
  while (si.count() > 0 && stats.rounds < options.max_rounds) {
    ++stats.rounds;
    if (!u.round(si.pairs, stats)) break;
    si = find_self_intersections(mesh);
  }
  stats.after = si.count();
  return stats;
}

}  // namespace evenmesh
