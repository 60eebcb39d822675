#include "engine/geometry/brute_force.h"

#include <algorithm>
#include <limits>

namespace evenmesh {

namespace detail {

ClosestHit no_closest_hit() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {Vec3::Constant(nan), Vec3::Constant(nan), FaceId(), std::numeric_limits<double>::infinity()};
}

SegmentHit no_segment_hit() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {Vec3::Constant(nan), kInvalidIndex, nan, std::numeric_limits<double>::infinity()};
}

RayHit ray_hit(const RayCandidate& c, FaceId face, double t_near, double t_far) {
  double u = std::max(c.u, 0.0), v = std::max(c.v, 0.0);
  if (u + v > 1) {
    const double sum = u + v;
    u /= sum;
    v /= sum;
  }
  return RayHit{std::clamp(c.t, t_near, t_far), face, Vec3(1 - u - v, u, v)};
}

}  // namespace detail

ClosestHit brute_force_closest_point(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                     const Vec3& q) {
  ClosestHit best = detail::no_closest_hit();
  double best_d2 = std::numeric_limits<double>::infinity();
  std::uint32_t best_id = kInvalidIndex;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    const detail::TriangleCandidate c =
        detail::triangle_candidate(q, positions[t[0]], positions[t[1]], positions[t[2]]);
    const auto id = static_cast<std::uint32_t>(i);
    if (!detail::precedes(c.squared_distance, id, best_d2, best_id)) continue;
    best_d2 = c.squared_distance;
    best_id = id;
    best.point = c.point;
    best.barycentric = c.barycentric;
  }
  if (best_id != kInvalidIndex) {
    best.face = FaceId(best_id);
    best.distance = std::sqrt(best_d2);
  }
  return best;
}

SegmentHit brute_force_closest_point_on_segments(std::span<const Vec3> positions, std::span<const Segment> segments,
                                                 const Vec3& q) {
  SegmentHit best = detail::no_segment_hit();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const detail::SegmentCandidate c =
        detail::segment_candidate(q, positions[segments[i][0]], positions[segments[i][1]]);
    const auto id = static_cast<std::uint32_t>(i);
    if (!detail::precedes(c.squared_distance, id, best_d2, best.segment)) continue;
    best_d2 = c.squared_distance;
    best.segment = id;
    best.point = c.point;
    best.t = c.t;
  }
  if (best.segment != kInvalidIndex) best.distance = std::sqrt(best_d2);
  return best;
}

std::optional<RayHit> brute_force_intersect(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                            const Vec3& origin, const Vec3& direction, double t_near, double t_far) {
  std::optional<detail::RayCandidate> best;
  std::uint32_t best_id = kInvalidIndex;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    const auto c =
        detail::ray_candidate(origin, direction, t_near, t_far, positions[t[0]], positions[t[1]], positions[t[2]]);
    const auto id = static_cast<std::uint32_t>(i);
    if (!c || !detail::precedes(c->t, id, best ? best->t : std::numeric_limits<double>::infinity(), best_id)) continue;
    best = c;
    best_id = id;
  }
  if (!best) return std::nullopt;
  return detail::ray_hit(*best, FaceId(best_id), t_near, t_far);
}

}  // namespace evenmesh
