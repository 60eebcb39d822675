// The sampled curve distance on cases whose answer is known.
#include "engine/stats/curve_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace evenmesh {
namespace {

// A unit segment against a copy lifted by 0.25: every sample is 0.25 away, so max and mean are 0.25, and
// the covered fraction is 1 with a tolerance above that, 0 below.
TEST(CurveDistance, ParallelSegmentsAreTheirOffsetApart) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 0.25, 0}, {1, 0.25, 0}};
  const std::vector<Segment> a = {{0, 1}}, b = {{2, 3}};
  const CurveDistance d = curve_distance({p, a}, {p, b}, 0.1, 0.3);
  EXPECT_NEAR(d.a_to_b.max, 0.25, 1e-12);
  EXPECT_NEAR(d.a_to_b.mean, 0.25, 1e-12);
  EXPECT_NEAR(d.a_to_b.length, 1.0, 1e-12);
  EXPECT_EQ(d.a_to_b.samples, 11u);
  EXPECT_DOUBLE_EQ(d.a_to_b.covered, 1.0);
  EXPECT_DOUBLE_EQ(curve_distance({p, a}, {p, b}, 0.1, 0.2).b_to_a.covered, 0.0);
}

// Half of a's length has no counterpart in b: the covered fraction is one half, the one-sided distance
// from a is the far end's distance, and b lies on a (distance 0 from b).
TEST(CurveDistance, CoverageIsLengthWeighted) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  const std::vector<Segment> a = {{0, 1}, {1, 2}}, b = {{0, 1}};
  const CurveDistance d = curve_distance({p, a}, {p, b}, 0.01, 1e-9);
  EXPECT_NEAR(d.a_to_b.covered, 0.5, 0.01);
  EXPECT_NEAR(d.a_to_b.max, 1.0, 1e-12);
  EXPECT_NEAR(d.a_to_b.mean, 0.25, 0.01);
  EXPECT_DOUBLE_EQ(d.b_to_a.max, 0.0);
  EXPECT_DOUBLE_EQ(d.hausdorff(), 1.0);
}

TEST(CurveDistance, EmptySetsAreHandled) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Segment> a = {{0, 1}}, none;
  const CurveDistance d = curve_distance({p, a}, {p, none}, 0.1, 0.1);
  EXPECT_TRUE(std::isinf(d.a_to_b.max));
  EXPECT_DOUBLE_EQ(d.a_to_b.covered, 0.0);
  EXPECT_DOUBLE_EQ(d.b_to_a.max, 0.0);
  EXPECT_DOUBLE_EQ(d.b_to_a.covered, 1.0);
  EXPECT_DOUBLE_EQ(d.b_to_a.length, 0.0);
}

}  // namespace
}  // namespace evenmesh
