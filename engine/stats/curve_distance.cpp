#include "engine/stats/curve_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evenmesh {
namespace {

struct Samples {
  std::vector<Vec3> points;
  std::vector<double> weights;  // the curve length each point stands for
  double length = 0;
};

Samples sample_curves(const CurveSet& c, double spacing) {
  Samples s;
  for (const Segment& seg : c.segments) {
    const Vec3& p = c.positions[seg[0]];
    const Vec3& q = c.positions[seg[1]];
    const double len = (q - p).norm();
    const auto pieces = static_cast<std::size_t>(std::max(1.0, std::ceil(len / spacing)));
    const double w = len / double(pieces);
    s.length += len;
    // pieces + 1 points: the two ends carry half a piece each.
    for (std::size_t k = 0; k <= pieces; ++k) {
      const double t = double(k) / double(pieces);
      s.points.push_back((1 - t) * p + t * q);
      s.weights.push_back(k == 0 || k == pieces ? 0.5 * w : w);
    }
  }
  return s;
}

OneSidedCurveDistance one_side(const CurveSet& from, const CurveSet& to, double spacing, double tolerance) {
  OneSidedCurveDistance d;
  if (from.segments.empty()) return d;
  const Samples s = sample_curves(from, spacing);
  d.length = s.length;
  d.samples = s.points.size();
  if (to.segments.empty()) {
    d.max = d.mean = std::numeric_limits<double>::infinity();
    d.covered = 0;
    return d;
  }
  const SegmentBvh bvh(to.positions, to.segments);
  std::vector<SegmentHit> hits(s.points.size());
  bvh.closest_points(s.points, hits);
  double weighted = 0, total = 0, within = 0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    d.max = std::max(d.max, hits[i].distance);
    weighted += s.weights[i] * hits[i].distance;
    total += s.weights[i];
    if (hits[i].distance <= tolerance) within += s.weights[i];
  }
  d.mean = total > 0 ? weighted / total : 0;
  d.covered = total > 0 ? within / total : 1;
  return d;
}

}  // namespace

CurveDistance curve_distance(const CurveSet& a, const CurveSet& b, double spacing, double tolerance) {
  return {one_side(a, b, spacing, tolerance), one_side(b, a, spacing, tolerance)};
}

std::vector<Segment> feature_segments(const Mesh& mesh) {
  std::vector<Segment> out;
  for (std::uint32_t i = 0; i < mesh.halfedge_capacity(); ++i) {
    const HalfedgeId h(i);
    if (mesh.is_deleted(h) || !mesh.is_edge_representative(h) || !(mesh.halfedge_flags(h) & kEdgeFeature)) continue;
    out.push_back({mesh.from_vertex(h).idx(), mesh.to_vertex(h).idx()});
  }
  return out;
}

}  // namespace evenmesh
