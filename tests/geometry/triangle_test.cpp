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

// edge_folds: an ordinary edge folds when it crosses the limit; a crease, which may turn by any angle, only
// when it folds flat (past 160 degrees) and further than it was.
TEST(Triangle, EdgeFoldsHoldsCreasesToAFlatFoldOnly) {
  const Vec3 up(0, 0, 1);
  const auto turned = [](double deg) {  // a unit normal turned from +z by deg about the x axis
    const double r = deg * 3.141592653589793 / 180;
    return Vec3(0, -std::sin(r), std::cos(r));
  };
  EXPECT_TRUE(edge_folds(up, turned(80), up, turned(100), 0, false));
  EXPECT_FALSE(edge_folds(up, turned(100), up, turned(120), 0, false)) << "folded already";
  EXPECT_FALSE(edge_folds(up, turned(80), up, turned(100), 0, true)) << "a crease may pass 90";
  EXPECT_FALSE(edge_folds(up, turned(150), up, turned(155), 0, true));
  EXPECT_TRUE(edge_folds(up, turned(150), up, turned(170), 0, true));
  EXPECT_FALSE(edge_folds(up, turned(175), up, turned(170), 0, true)) << "a flat fold may open";
  EXPECT_TRUE(edge_folds(up, turned(170), up, turned(175), 0, true)) << "but not close further";
  EXPECT_FALSE(edge_folds(Vec3::Zero(), turned(150), up, turned(179), 0, true)) << "no orientation before";
  EXPECT_TRUE(edge_folds(up, turned(150), Vec3::Zero(), turned(150), 0, true)) << "degenerate now";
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
