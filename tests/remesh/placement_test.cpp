#include "engine/remesh/placement.h"

#include <gtest/gtest.h>

#include <array>

namespace evenmesh {
namespace {

TEST(Placement, SymmetricSplitLandsInTheMiddle) {
  // Edge (a, b) with its opposite vertices placed symmetrically: the energy is symmetric in t <-> 1 - t and
  // has its minimum at the midpoint.
  const Vec3 a(0, 0, 0), b(2, 0, 0);
  const std::array<Vec3, 4> nb{a, b, Vec3(1, 1.2, 0), Vec3(1, -1.2, 0)};
  EXPECT_NEAR(optimal_segment_parameter(a, b, nb, 1.1), 0.5, 1e-6);
}

TEST(Placement, SingleNeighbourGivesTheTargetDistance) {
  // With a as the only neighbour the minimum of (|P - a| - c)^2 is at |P - a| = c.
  const Vec3 a(0, 0, 0), b(4, 0, 0);
  const std::array<Vec3, 1> nb{a};
  EXPECT_NEAR(optimal_segment_parameter(a, b, nb, 1.0), 0.25, 1e-6);
  // Beyond the segment the answer clamps to the end.
  EXPECT_NEAR(optimal_segment_parameter(a, b, nb, 10.0), 1.0, 1e-9);
}

TEST(Placement, ResultIsNoWorseThanAnySample) {
  const Vec3 a(0.1, -0.3, 0.2), b(1.7, 0.4, -0.5);
  const std::array<Vec3, 6> nb{Vec3(0, 1, 0),    Vec3(1, 1, 1),    Vec3(2, 0, 0),
                               Vec3(-1, 0, 0.5), Vec3(0.5, -1, 0), Vec3(1, 0, -1)};
  const double t = optimal_segment_parameter(a, b, nb, 0.9);
  const double ft = placement_energy(a, b, nb, 0.9, t);
  for (int i = 0; i <= 1000; ++i) EXPECT_LE(ft, placement_energy(a, b, nb, 0.9, i / 1000.0) + 1e-9);
}

}  // namespace
}  // namespace evenmesh
