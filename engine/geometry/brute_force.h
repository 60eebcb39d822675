#pragma once
// Brute-force twins of the BVH queries (O(n) loops over all primitives), used as test oracles, and the
// per-primitive kernels that both they and engine/geometry/bvh.cpp use, so that the two agree bit for bit.
//
// Tie rule (shared with TriangleBvh / SegmentBvh): the result is the lexicographic minimum of
// (squared distance, primitive index) over all primitives.
//
// Thread safety: pure functions, re-entrant. No input validation beyond what the loops need: indices must be
// in range (the BVH constructors check that; these functions do not).

#include "engine/core/types.h"
#include "engine/geometry/bvh.h"
#include "engine/geometry/triangle.h"
#include "engine/mesh/soup.h"

#include <cmath>
#include <cstdint>
#include <span>

namespace evenmesh {

/// The closest point of the triangles to q (face = triangle index); invalid result when there are none.
ClosestHit brute_force_closest_point(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                     const Vec3& q);

/// The closest point of the segments to q; invalid result when there are none.
SegmentHit brute_force_closest_point_on_segments(std::span<const Vec3> positions, std::span<const Segment> segments,
                                                 const Vec3& q);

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

/// The tie rule: does (d2, id) come before (best_d2, best_id)? NaN never does.
inline bool precedes(double d2, std::uint32_t id, double best_d2, std::uint32_t best_id) {
  return d2 < best_d2 || (d2 == best_d2 && id < best_id);
}

/// The result for an empty primitive set.
ClosestHit no_closest_hit();
SegmentHit no_segment_hit();

}  // namespace detail
}  // namespace evenmesh
