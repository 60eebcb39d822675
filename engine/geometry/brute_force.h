#pragma once
// Brute-force twins of the BVH queries (O(n) loops over all primitives), used as test oracles, and the
// per-primitive kernels that both they and engine/geometry/bvh.cpp use, so that the two agree bit for bit.
// Same tie rule as TriangleBvh. Pure and re-entrant; indices must be in range (not checked here).
// Design: docs/architecture.md, "BVH".

#include "engine/core/types.h"
#include "engine/geometry/bvh.h"
#include "engine/geometry/triangle.h"
#include "engine/mesh/soup.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>

namespace evenmesh {

/// The closest point of the triangles to q (face = triangle index); invalid result when there are none.
ClosestHit brute_force_closest_point(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                     const Vec3& q);

/// The closest point of the segments to q; invalid result when there are none.
SegmentHit brute_force_closest_point_on_segments(std::span<const Vec3> positions, std::span<const Segment> segments,
                                                 const Vec3& q);

/// The first hit of the ray origin + t·direction, t in [t_near, t_far], over all triangles, as
/// TriangleBvh::intersect reports it.
std::optional<RayHit> brute_force_intersect(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                            const Vec3& origin, const Vec3& direction, double t_near, double t_far);

namespace detail {

/// Closest point, barycentric coordinates and squared distance from q to triangle abc.
struct TriangleCandidate {
  Vec3 point;
  Vec3 barycentric;
  double squared_distance;
};

/// closest_point_on_triangle(), plus a fallback for degenerate triangles where it produces non-finite
/// values: the nearest of the three edges (the first one on ties).
inline TriangleCandidate triangle_candidate(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const TrianglePoint tp = closest_point_on_triangle(q, a, b, c);
  const double d2 = (tp.point - q).squaredNorm();
  if (std::isfinite(d2)) return {tp.point, tp.barycentric, d2};
  TriangleCandidate best{a, {1, 0, 0}, (a - q).squaredNorm()};
  const Vec3* corners[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Vec3& u = *corners[e];
    const Vec3& v = *corners[(e + 1) % 3];
    double t = 0;
    const Vec3 p = closest_point_on_segment(q, u, v, &t);
    const double e2 = (p - q).squaredNorm();
    if (e2 < best.squared_distance) {
      Vec3 w = Vec3::Zero();
      w[e] = 1 - t;
      w[(e + 1) % 3] = t;
      best = {p, w, e2};
    }
  }
  return best;
}

/// Closest point, parameter and squared distance from q to segment ab.
struct SegmentCandidate {
  Vec3 point;
  double t;
  double squared_distance;
};

inline SegmentCandidate segment_candidate(const Vec3& q, const Vec3& a, const Vec3& b) {
  double t = 0;
  const Vec3 p = closest_point_on_segment(q, a, b, &t);
  return {p, t, (p - q).squaredNorm()};
}

/// A ray's hit on one triangle: origin + t·direction = (1 - u - v)·a + u·b + v·c.
struct RayCandidate {
  double t, u, v;
};

/// Moeller-Trumbore in double precision. Hits on an edge are accepted from both sides (a margin of 1e-9 in
/// the barycentric coordinates), so a ray through an edge or a vertex is never lost between two faces. A ray
/// (numerically) in the plane of the triangle, and a degenerate triangle, give no hit; so does a t outside
/// [t_near, t_far].
inline std::optional<RayCandidate> ray_candidate(const Vec3& origin, const Vec3& direction, double t_near, double t_far,
                                                 const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double kEdgeMargin = 1e-9;
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = direction.cross(e2);
  const double det = e1.dot(p);
  // |det| > 1e-14 |e1| |e2| |d|, squared (no square roots in the kernel of every ray-triangle test).
  if (!(det * det > 1e-28 * e1.squaredNorm() * e2.squaredNorm() * direction.squaredNorm())) return std::nullopt;
  const double inv = 1.0 / det;
  const Vec3 s = origin - a;
  const double u = s.dot(p) * inv;
  if (!(u >= -kEdgeMargin && u <= 1 + kEdgeMargin)) return std::nullopt;
  const Vec3 qv = s.cross(e1);
  const double v = direction.dot(qv) * inv;
  if (!(v >= -kEdgeMargin && u + v <= 1 + kEdgeMargin)) return std::nullopt;
  const double t = e2.dot(qv) * inv;
  if (!(t >= t_near && t <= t_far)) return std::nullopt;
  return RayCandidate{t, u, v};
}

/// The reported hit: barycentric coordinates clamped to the triangle, t to [t_near, t_far].
RayHit ray_hit(const RayCandidate& c, FaceId face, double t_near, double t_far);

/// The tie rule: does (d2, id) come before (best_d2, best_id)? NaN never does.
inline bool precedes(double d2, std::uint32_t id, double best_d2, std::uint32_t best_id) {
  return d2 < best_d2 || (d2 == best_d2 && id < best_id);
}

/// The result for an empty primitive set.
ClosestHit no_closest_hit();
SegmentHit no_segment_hit();

}  // namespace detail
}  // namespace evenmesh
