#include "engine/geometry/triangle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

namespace evenmesh {
namespace {

// Scans contain zero-area faces: a repeated corner or three collinear corners. Their closest point must be the
// closest point of their edges, never NaN (a NaN here once reached an output file through the projection).
TEST(Triangle, DegenerateTrianglesGiveTheClosestPointOfTheirEdges) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(3, 0, 0);
  const Vec3 queries[] = {Vec3(0.5, 1, 0), Vec3(2.0, -0.3, 0.4), Vec3(-1, 0.2, 0), Vec3(5, 1, 1), Vec3(1, 0, 2)};
  for (const Vec3& q : queries) {
    // The expected point: the projection onto the segment from 0 to 3 on the x axis.
    const Vec3 expected(std::clamp(q.x(), 0.0, 3.0), 0, 0);
    for (const auto& [p0, p1, p2] : {std::array<Vec3, 3>{a, b, c}, std::array<Vec3, 3>{a, a, c},
                                     std::array<Vec3, 3>{c, a, a}, std::array<Vec3, 3>{b, c, a}}) {
      const TrianglePoint tp = closest_point_on_triangle(q, p0, p1, p2);
      ASSERT_TRUE(tp.point.allFinite()) << q.transpose();
      ASSERT_TRUE(tp.barycentric.allFinite()) << q.transpose();
      EXPECT_NEAR((tp.point - expected).norm(), 0.0, 1e-12) << q.transpose();
      EXPECT_NEAR(tp.barycentric.sum(), 1.0, 1e-12);
      EXPECT_TRUE(
          (tp.barycentric[0] * p0 + tp.barycentric[1] * p1 + tp.barycentric[2] * p2).isApprox(tp.point, 1e-12) ||
          tp.point.norm() < 1e-12);
    }
    // All three corners in one point.
    const TrianglePoint tp = closest_point_on_triangle(q, b, b, b);
    EXPECT_EQ(tp.point, b);
  }
}

}  // namespace
}  // namespace evenmesh
