// Valence and angle statistics on generated meshes whose values are known by construction.
#include "engine/stats/quality.h"

#include "engine/mesh/build.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

// A 4-by-4 grid with parallel diagonals: its 9 interior vertices have valence 6, none of its 16 boundary
// vertices does, so the all-vertex and the interior figures differ and both are exact.
TEST(MeshQuality, InteriorValenceSixLeavesTheBoundaryOut) {
  const MeshQuality q = mesh_quality(build_mesh(test::grid(4, 4)).mesh);
  EXPECT_DOUBLE_EQ(q.regular_percent, 100.0 * 9 / 25);
  EXPECT_DOUBLE_EQ(q.interior_regular_percent, 100.0);
  EXPECT_EQ(q.valence_histogram[6], 9u);
  EXPECT_NEAR(q.min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-9);
}

// A closed mesh has no boundary: the two figures agree (the icosphere's 12 valence-5 vertices).
TEST(MeshQuality, ClosedMeshHasEqualFigures) {
  const MeshQuality q = mesh_quality(build_mesh(test::icosphere(2)).mesh);
  EXPECT_DOUBLE_EQ(q.regular_percent, 100.0 * 150 / 162);
  EXPECT_DOUBLE_EQ(q.interior_regular_percent, q.regular_percent);
  EXPECT_EQ(q.valence_histogram[5], 12u);
}

}  // namespace
}  // namespace evenmesh
