#include "engine/geometry/triangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace evenmesh {
namespace {

TEST(Triangle, FastAngleMatchesAtan2) {
  double worst = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double a = 3.141592653589793 * i / 20000;
    for (double r : {1e-6, 1.0, 1e6}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(fast_angle(std::abs(y), x) - std::atan2(std::abs(y), x)));
    }
  }
  EXPECT_LT(worst, 2e-6);
  EXPECT_EQ(fast_angle(0, 0), 0.0);
  EXPECT_NEAR(fast_angle(0, -1), 3.141592653589793, 1e-12);
}

TEST(Triangle, ClosestPointRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 0), a, b, c).point, a);
  EXPECT_EQ(closest_point_on_triangle(Vec3(2, -0.5, 0), a, b, c).point, b);
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.5, -1, 3), a, b, c).point.isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.2, 0.3, 5), a, b, c).point.isApprox(Vec3(0.2, 0.3, 0)));
  const TrianglePoint hyp = closest_point_on_triangle(Vec3(1, 1, 0), a, b, c);
  EXPECT_TRUE(hyp.point.isApprox(Vec3(0.5, 0.5, 0)));
  EXPECT_NEAR(hyp.barycentric.sum(), 1.0, 1e-15);
}

}  // namespace
}  // namespace evenmesh
