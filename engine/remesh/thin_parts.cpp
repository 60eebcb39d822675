#include "engine/remesh/thin_parts.h"

#include "engine/geometry/triangle.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace evenmesh {

bool ThinParts::any() const {
  return std::any_of(opposite_distance.begin(), opposite_distance.end(),
                     [](float d) { return d != std::numeric_limits<float>::infinity(); });
}

ThinParts find_thin_parts(const ReferenceSurface& reference, double radius) {
  const TriangleBvh& bvh = reference.triangles();
  const std::span<const Triangle> tris = bvh.triangles();
  const std::span<const Vec3> pos = bvh.positions();
  ThinParts parts;
  parts.radius = radius;
  parts.opposite_distance.assign(tris.size(), std::numeric_limits<float>::infinity());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris.size(), 256), [&](const auto& range) {
    for (std::size_t f = range.begin(); f != range.end(); ++f) {
      const Triangle& t = tris[f];
      const Vec3 n = triangle_normal(pos[t[0]], pos[t[1]], pos[t[2]]);
      if (n.squaredNorm() == 0) continue;
      const Vec3 c = (pos[t[0]] + pos[t[1]] + pos[t[2]]) / 3;
      const ClosestHit hit = bvh.closest_point_facing(c, -n, 0.5, radius);
      if (hit.face.valid()) parts.opposite_distance[f] = float(hit.distance);
    }
  });
  return parts;
}

ThinAreaStats thin_area(const ReferenceSurface& reference, const ThinParts& parts, double distance) {
  const TriangleBvh& bvh = reference.triangles();
  const std::span<const Triangle> tris = bvh.triangles();
  const std::span<const Vec3> pos = bvh.positions();
  ThinAreaStats s;
  for (std::size_t f = 0; f < tris.size() && f < parts.opposite_distance.size(); ++f) {
    if (!(parts.opposite_distance[f] <= distance)) continue;
    const Triangle& t = tris[f];
    ++s.faces;
    s.area += 0.5 * (pos[t[1]] - pos[t[0]]).cross(pos[t[2]] - pos[t[0]]).norm();
  }
  return s;
}

}  // namespace evenmesh
