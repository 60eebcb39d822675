#pragma once
// Whether a point lies within a fixed distance of any of a set of points: a hash grid of cells as wide as
// the distance, so a query reads the 27 cells around its own. For a few thousand points queried often (the
// vertices of a frozen boundary, against the midpoints of the edges outside the interval).

#include "engine/core/types.h"

#include <array>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace evenmesh {

class NearPoints {
 public:
  /// `radius` > 0 and finite; points that are not finite are left out.
  NearPoints(std::span<const Vec3> points, double radius);

  /// True when some point lies within `radius` of p (distance <= radius).
  [[nodiscard]] bool near(const Vec3& p) const;
  [[nodiscard]] std::size_t size() const { return points_.size(); }

 private:
  [[nodiscard]] std::array<std::int64_t, 3> cell_of(const Vec3& p) const;
  [[nodiscard]] static std::uint64_t key_of(std::int64_t x, std::int64_t y, std::int64_t z);

  double radius_;
  std::vector<Vec3> points_;                                            // by cell
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // key -> [begin, end)
};

}  // namespace evenmesh
