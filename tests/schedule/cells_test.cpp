#include "engine/schedule/cells.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace evenmesh {
namespace {

std::vector<Vec3> random_points(std::size_t n, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-extent, extent);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(coord(rng), coord(rng), coord(rng));
  return points;
}

// The contract, by brute force: every item once, ascending within its cell, and any two items in different
// cells of one class farther apart than the radius (so that work within the radius of each cannot meet).
TEST(CellSchedule, CellsOfAClassAreFartherApartThanTheRadius) {
  const std::vector<Vec3> points = random_points(1500, 3.0, 7);
  std::vector<std::uint32_t> items;
  for (std::uint32_t i = 0; i < points.size(); i += 2) items.push_back(i);  // every other point
  const double radius = 0.7;
  const CellSchedule s = schedule_by_cells(points, items, radius);
  ASSERT_EQ(s.class_offsets.size(), 9u);
  EXPECT_EQ(s.class_offsets.front(), 0u);
  EXPECT_EQ(s.class_offsets.back(), s.num_cells());
  EXPECT_TRUE(std::is_sorted(s.class_offsets.begin(), s.class_offsets.end()));
  std::vector<std::uint32_t> all = s.items;
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, items);
  std::vector<std::uint32_t> cell_of(points.size(), ~0u), class_of(points.size(), ~0u);
  for (std::uint32_t c = 0; c < 8; ++c)
    for (std::uint32_t k = s.class_offsets[c]; k < s.class_offsets[c + 1]; ++k) {
      const auto cell = s.cell_items(k);
      EXPECT_FALSE(cell.empty());
      EXPECT_TRUE(std::is_sorted(cell.begin(), cell.end()));
      for (std::uint32_t i : cell) {
        cell_of[i] = k;
        class_of[i] = c;
      }
    }
  std::size_t pairs_checked = 0;
  for (std::uint32_t a : items)
    for (std::uint32_t b : items)
      if (a < b && class_of[a] == class_of[b] && cell_of[a] != cell_of[b]) {
        ++pairs_checked;
        EXPECT_GT((points[a] - points[b]).norm(), radius) << a << " " << b;
      }
  EXPECT_GT(pairs_checked, 1000u);  // the classes hold many cells: the check is not empty
  EXPECT_GT(s.num_cells(), 100u);
}

TEST(CellSchedule, DoesNotDependOnTheThreadCount) {
  const std::vector<Vec3> points = random_points(20000, 10.0, 11);
  std::vector<std::uint32_t> items(points.size());
  for (std::uint32_t i = 0; i < items.size(); ++i) items[i] = std::uint32_t(items.size()) - 1 - i;  // descending
  const CellSchedule one = run_with_threads(1, [&] { return schedule_by_cells(points, items, 0.5); });
  const CellSchedule three = run_with_threads(3, [&] { return schedule_by_cells(points, items, 0.5); });
  EXPECT_EQ(one.items, three.items);
  EXPECT_EQ(one.cell_offsets, three.cell_offsets);
  EXPECT_EQ(one.class_offsets, three.class_offsets);
}

TEST(CellSchedule, EmptyItemsAndBadRadius) {
  const std::vector<Vec3> points = random_points(10, 1.0, 3);
  const CellSchedule s = schedule_by_cells(points, {}, 1.0);
  EXPECT_EQ(s.num_cells(), 0u);
  EXPECT_TRUE(s.items.empty());
  EXPECT_EQ(s.class_offsets, std::vector<std::uint32_t>(9, 0));
  const std::vector<std::uint32_t> items = {0, 1};
  // Points very far out in cells alias other cells (here all three share one) rather than overflow.
  const std::vector<Vec3> far = {Vec3(1e300, 0, 0), Vec3(-1e300, 0, 0), Vec3(0, 0, 0)};
  const std::vector<std::uint32_t> all = {0, 1, 2};
  const CellSchedule aliased = schedule_by_cells(far, all, 1e-3);
  EXPECT_EQ(aliased.items.size(), 3u);
  EXPECT_EQ(aliased.cell_offsets.size(), 2u);
  EXPECT_THROW((void)schedule_by_cells(points, items, 0.0), InternalError);
  EXPECT_THROW((void)schedule_by_cells(points, items, std::numeric_limits<double>::infinity()), InternalError);
}

}  // namespace
}  // namespace evenmesh
