// NearPoints against brute force: every query answers as testing all points by distance would.
#include "engine/core/error.h"
#include "engine/geometry/near_points.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace evenmesh {
namespace {

bool brute_near(const std::vector<Vec3>& points, const Vec3& p, double r) {
  for (const Vec3& q : points)
    if ((q - p).squaredNorm() <= r * r) return true;
  return false;
}

TEST(NearPoints, AnswersAsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const double r : {0.01, 0.05, 0.3, 5.0}) {
    std::vector<Vec3> points(500);
    for (Vec3& p : points) p = Vec3(u(rng), u(rng), 0.2 * u(rng));
    const NearPoints near(points, r);
    int hits = 0;
    for (int i = 0; i < 4000; ++i) {
      const Vec3 q(1.2 * u(rng), 1.2 * u(rng), 0.3 * u(rng));
      const bool expected = brute_near(points, q, r);
      EXPECT_EQ(near.near(q), expected) << "r " << r << " query " << q.transpose();
      hits += expected;
    }
    // Both answers occur at the small radii, so the comparison is not of one constant.
    if (r < 1) {
      EXPECT_GT(hits, 0);
    }
    if (r < 0.1) {
      EXPECT_LT(hits, 4000);
    }
  }
}

TEST(NearPoints, DistanceExactlyTheRadiusIsNear) {
  const std::vector<Vec3> points = {Vec3(0, 0, 0)};
  const NearPoints near(points, 0.5);
  EXPECT_TRUE(near.near(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(near.near(Vec3(-0.5, 0, 0)));  // in the cell on the other side
  EXPECT_FALSE(near.near(Vec3(0.5000001, 0, 0)));
}

TEST(NearPoints, NonFinitePointsAndQueriesAreNeverNear) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> points = {Vec3(nan, 0, 0), Vec3(1e300, 0, 0)};
  const NearPoints near(points, 1e-300);  // cell coordinates far beyond 64 bits: clamped, still exact
  EXPECT_EQ(near.size(), 1u);
  EXPECT_TRUE(near.near(Vec3(1e300, 0, 0)));
  EXPECT_FALSE(near.near(Vec3(0, 0, 0)));
  EXPECT_FALSE(near.near(Vec3(nan, 0, 0)));
  EXPECT_THROW(NearPoints(points, 0.0), InputError);
  EXPECT_THROW(NearPoints(points, nan), InputError);
}

}  // namespace
}  // namespace evenmesh
