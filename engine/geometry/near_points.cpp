#include "engine/geometry/near_points.h"

#include "engine/core/error.h"

#include <algorithm>
#include <cmath>

namespace evenmesh {

NearPoints::NearPoints(std::span<const Vec3> points, double radius) : radius_(radius) {
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError("NearPoints: the radius must be > 0 and finite");
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const auto c = cell_of(points[i]);
    keyed.emplace_back(key_of(c[0], c[1], c[2]), i);
  }
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(keyed.size());
  for (std::size_t k = 0; k < keyed.size();) {
    const std::size_t begin = k;
    for (; k < keyed.size() && keyed[k].first == keyed[begin].first; ++k) points_.push_back(points[keyed[k].second]);
    cells_.emplace(keyed[begin].first, std::pair{std::uint32_t(begin), std::uint32_t(k)});
  }
}

std::array<std::int64_t, 3> NearPoints::cell_of(const Vec3& p) const {
  // Clamped so that the conversion is defined however small the radius is against the coordinates.
  const auto cell = [&](double x) { return std::int64_t(std::clamp(std::floor(x / radius_), -0x1p60, 0x1p60)); };
  return {cell(p.x()), cell(p.y()), cell(p.z())};
}

// Distinct for cell coordinates within ±2^20 of each other's wrap; two cells that alias only cost a few
// distance tests more, never a wrong answer (every candidate is tested by distance).
std::uint64_t NearPoints::key_of(std::int64_t x, std::int64_t y, std::int64_t z) {
  const auto part = [](std::int64_t v) { return std::uint64_t(v) & ((std::uint64_t(1) << 21) - 1); };
  return part(x) | (part(y) << 21) | (part(z) << 42);
}

bool NearPoints::near(const Vec3& p) const {
  if (points_.empty() || !p.allFinite()) return false;
  const auto c = cell_of(p);
  const double r2 = radius_ * radius_;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(key_of(c[0] + dx, c[1] + dy, c[2] + dz));
        if (it == cells_.end()) continue;
        for (std::uint32_t i = it->second.first; i < it->second.second; ++i)
          if ((points_[i] - p).squaredNorm() <= r2) return true;
      }
  return false;
}

}  // namespace evenmesh
