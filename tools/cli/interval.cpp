#include "tools/cli/interval.h"

#include "engine/core/error.h"
#include "engine/stats/edge_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace evenmesh::cli {

void check_interval(const IntervalArgs& interval) {
  if (!std::isfinite(interval.emin) || !std::isfinite(interval.emax))
    throw InputError("--emin and --emax must be finite numbers");
  if (interval.emin <= 0) throw InputError("--emin must be > 0");
  if (interval.emax <= interval.emin) throw InputError("--emax must be greater than --emin");
}

double relative_scale(const Mesh& mesh, double bbox_diagonal, RelativeTo relative_to) {
  switch (relative_to) {
    case RelativeTo::kMeanEdge:
      return mean_edge_length(mesh);
    case RelativeTo::kBboxDiagonal:
      return bbox_diagonal;
    case RelativeTo::kAbsolute:
      break;
  }
  return 1.0;
}

double relative_scale(const BuildResult& built, RelativeTo relative_to) {
  return relative_scale(built.mesh, built.report.soup.bbox_diagonal, relative_to);
}

double relative_scale(const TriangleSoup& soup, RelativeTo relative_to) {
  double scale = 1;
  if (relative_to == RelativeTo::kMeanEdge) {
    std::vector<std::uint64_t> keys;
    for (const Triangle& t : soup.triangles)
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t a = t[std::size_t(i)], b = t[std::size_t((i + 1) % 3)];
        if (a != b) keys.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
      }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    double sum = 0;
    for (const std::uint64_t k : keys)
      sum += (soup.positions[std::uint32_t(k >> 32)] - soup.positions[std::uint32_t(k)]).norm();
    scale = keys.empty() ? 0 : sum / double(keys.size());
  } else if (relative_to == RelativeTo::kBboxDiagonal) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Triangle& t : soup.triangles)
      for (const std::uint32_t v : t) lo = lo.cwiseMin(soup.positions[v]), hi = hi.cwiseMax(soup.positions[v]);
    scale = soup.triangles.empty() ? 0 : (hi - lo).norm();
  }
  if (!(scale > 0) || !std::isfinite(scale))
    throw InputError("the reference mesh has no extent to scale --emin / --emax by");
  return scale;
}

Interval resolve_interval(const IntervalArgs& interval, const Mesh& mesh, double bbox_diagonal) {
  check_interval(interval);
  const double scale = relative_scale(mesh, bbox_diagonal, interval.relative_to);
  return {interval.emin * scale, interval.emax * scale, scale};
}

Interval resolve_interval(const IntervalArgs& interval, const BuildResult& built) {
  return resolve_interval(interval, built.mesh, built.report.soup.bbox_diagonal);
}

}  // namespace evenmesh::cli
