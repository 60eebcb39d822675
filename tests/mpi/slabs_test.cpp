// The partition of evenmesh-mpi (tools/mpi/slabs.h): slabs of equal area across the longest axis.
#include "tools/mpi/slabs.h"

#include "engine/core/error.h"
#include "engine/geometry/triangle.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <vector>

namespace evenmesh::mpi {
namespace {

std::vector<double> area_per_slab(const TriangleSoup& soup, const Slabs& slabs) {
  std::vector<double> area(slabs.cuts.size() + 1, 0.0);
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    const Triangle& t = soup.triangles[f];
    area[std::size_t(slab_of(slabs, centroid_coordinate(soup, f, slabs.axis)))] +=
        triangle_area(soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]);
  }
  return area;
}

TEST(Slabs, CutTheLongestAxisIntoEqualAreas) {
  // A 4 x 1 grid of 400 x 100 cells, its x axis the longest: 4 slabs of a quarter of the area each.
  const TriangleSoup soup = test::grid(400, 100, 0.01);
  const Slabs slabs = area_balanced_slabs(soup, 4);
  EXPECT_EQ(slabs.axis, 0);
  ASSERT_EQ(slabs.cuts.size(), 3u);
  EXPECT_TRUE(std::is_sorted(slabs.cuts.begin(), slabs.cuts.end()));
  const std::vector<double> area = area_per_slab(soup, slabs);
  for (const double a : area) EXPECT_NEAR(a, 1.0, 0.01);
  EXPECT_NEAR(thinnest_slab(slabs), 1.0, 0.01);
}

TEST(Slabs, WeighByAreaNotByFaceCount) {
  // The left half of a strip has cells 4 times as fine as the right half: by area, the cut is in the
  // middle, where by face count it would lie at a fifth of the length.
  TriangleSoup soup = test::grid(80, 10, 0.1);  // 8 x 1, cells 0.1
  const TriangleSoup fine = test::grid(160, 40, 0.025);  // 4 x 1, cells 0.025
  for (Vec3& p : soup.positions) p[0] += 4;  // the coarse one from x = 4 to 12
  const auto offset = std::uint32_t(soup.positions.size());
  soup.positions.insert(soup.positions.end(), fine.positions.begin(), fine.positions.end());
  for (Triangle t : fine.triangles) soup.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const Slabs slabs = area_balanced_slabs(soup, 2);
  ASSERT_EQ(slabs.cuts.size(), 1u);
  EXPECT_NEAR(slabs.cuts[0], 6.0, 0.1);
}

TEST(Slabs, SharesOfTheFacesGiveTheSameSlabs) {
  // What the ranks compute, each from its share of the faces: bounds combined by minimum, histograms summed.
  const TriangleSoup soup = test::icosphere(3);
  const Slabs whole = area_balanced_slabs(soup, 3);
  TriangleSoup shares[3];
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    TriangleSoup& s = shares[(f * 7) % 3];  // interleaved, as no rank's share is
    s.positions = soup.positions;
    s.triangles.push_back(soup.triangles[f]);
  }
  std::array<double, 6> bounds;
  bounds.fill(std::numeric_limits<double>::infinity());
  for (const TriangleSoup& s : shares) {
    const std::array<double, 6> b = face_bounds(s);
    for (std::size_t i = 0; i < 6; ++i) bounds[i] = std::min(bounds[i], b[i]);
  }
  EXPECT_EQ(bounds, face_bounds(soup));
  const int axis = longest_axis(bounds);
  const double low = bounds[std::size_t(axis)], high = -bounds[std::size_t(axis + 3)];
  const double diagonal = Vec3(-bounds[3] - bounds[0], -bounds[4] - bounds[1], -bounds[5] - bounds[2]).norm();
  std::vector<std::uint64_t> sum(kSlabBins, 0);
  for (const TriangleSoup& s : shares) {
    const std::vector<std::uint64_t> h = area_histogram(s, axis, low, high, area_quantum(diagonal, soup.triangles.size()));
    for (std::size_t i = 0; i < kSlabBins; ++i) sum[i] += h[i];
  }
  const Slabs combined = slabs_from_histogram(axis, low, high, sum, 3);
  EXPECT_EQ(combined.axis, whole.axis);
  EXPECT_EQ(combined.cuts, whole.cuts);  // bit for bit
  ASSERT_EQ(combined.cuts.size(), 2u);
  EXPECT_LT(combined.cuts[0], combined.cuts[1]);
}

TEST(Slabs, OnePartHasNoCut) {
  const Slabs slabs = area_balanced_slabs(test::icosphere(2), 1);
  EXPECT_TRUE(slabs.cuts.empty());
  EXPECT_EQ(slab_of(slabs, 123.0), 0);
}

TEST(Slabs, NoAreaIsAnInputError) {
  TriangleSoup flat;
  flat.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW((void)area_balanced_slabs(flat, 2), InputError);
}

}  // namespace
}  // namespace evenmesh::mpi
