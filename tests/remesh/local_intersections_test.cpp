// The local crossing count (engine/remesh/local_intersections.h): it equals the global count when its
// neighbourhood covers the whole mesh, and a replacement is counted as if it had been made.
#include "engine/remesh/local_intersections.h"

#include "engine/geometry/self_intersection.h"

#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace evenmesh {
namespace {

TEST(LocalIntersections, EqualsTheGlobalCountOverTheWholeMesh) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const VertexId v(3 * 7 + 3);
  const std::array seeds{v};
  LocalIntersections local(12);  // more rings than the grid has
  EXPECT_EQ(local.count(mesh, seeds), 0);
  for (const Vec3& offset : {Vec3(1.6, 0.2, 0), Vec3(2.5, 1.5, 0.01), Vec3(0.3, 0.1, 0.4)}) {
    mesh.position(v) = Vec3(3, 3, 0) + offset;
    EXPECT_EQ(std::uint64_t(local.count(mesh, seeds)), find_self_intersections(mesh).count()) << offset.transpose();
  }
  mesh.position(v) = Vec3(4.6, 3.2, 0);  // over its neighbour: its faces overlap theirs
  EXPECT_GT(local.count(mesh, seeds), 0);
}

TEST(LocalIntersections, CountsAReplacementAsIfItWereMade) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const VertexId v(3 * 7 + 3);
  const std::array seeds{v};
  const std::vector<FaceId> star = LocalIntersections::faces_at(mesh, seeds);
  EXPECT_EQ(star.size(), 6u) << "an interior grid vertex";
  const std::vector<LocalFace> now = LocalIntersections::faces_now(mesh, star);
  std::vector<LocalFace> moved = now;
  for (LocalFace& f : moved)
    for (int k = 0; k < 3; ++k)
      if (f.ids[std::size_t(k)] == v.idx()) f.corners[std::size_t(k)] = Vec3(4.6, 3.2, 0);
  LocalIntersections local(3);
  EXPECT_EQ(local.count_replacement(mesh, seeds, star, now), 0);
  const int predicted = local.count_replacement(mesh, seeds, star, moved);
  EXPECT_GT(predicted, 0);
  EXPECT_TRUE(local.replacement_adds(mesh, seeds, star, now, moved));
  EXPECT_FALSE(local.replacement_adds(mesh, seeds, star, moved, now)) << "taking the move back adds none";
  mesh.position(v) = Vec3(4.6, 3.2, 0);
  EXPECT_EQ(predicted, local.count(mesh, seeds)) << "the move made, counted directly";
  EXPECT_EQ(std::uint64_t(predicted), find_self_intersections(mesh).count());
}

TEST(LocalIntersections, SeesOnlyItsRings) {
  // Two vertices moved over a neighbour: one at the seed, one five rings away.
  Mesh mesh = test::make_mesh(test::grid(8, 8));
  const VertexId seed(1 * 9 + 1), far(6 * 9 + 6);
  mesh.position(seed) = Vec3(2.6, 1.2, 0);
  mesh.position(far) = Vec3(7.6, 6.2, 0);
  const std::uint64_t total = find_self_intersections(mesh).count();
  LocalIntersections near(2);
  const std::array seeds{seed};
  ASSERT_GT(near.count(mesh, seeds), 0);
  EXPECT_LT(std::uint64_t(near.count(mesh, seeds)), total);
}

// Two parallel sheets 0.5 apart, not connected: a vertex of the lower one pushed through the upper one
// crosses faces no ring of it reaches. The whole-mesh revert puts that move back, keeps a harmless move and
// keeps a crossing that was there before the moves.
TEST(RevertNewCrossings, PutsBackTheMovesThatCrossFacesAnywhereAndOnlyThose) {
  TriangleSoup soup = test::grid(6, 6);
  const TriangleSoup upper = test::grid(6, 6);
  const auto offset = std::uint32_t(soup.positions.size());
  for (const Vec3& p : upper.positions) soup.positions.push_back(p + Vec3(0, 0, 0.5));
  for (const Triangle& t : upper.triangles) soup.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  Mesh mesh = test::make_mesh(soup);
  const VertexId old_crossing(offset + 1 * 7 + 1), through(3 * 7 + 3), harmless(4 * 7 + 2);
  mesh.position(old_crossing) = Vec3(2.6, 1.2, 0.5);  // over its neighbour, before the moves
  const std::vector<Vec3> before(mesh.positions().begin(), mesh.positions().end());
  const std::uint64_t pairs_before = find_self_intersections(mesh).count();
  ASSERT_GT(pairs_before, 0u);
  mesh.position(through) = Vec3(3, 3, 1.0);
  mesh.position(harmless) = Vec3(2, 4, 0.1);
  LocalIntersections rings(4);
  ASSERT_FALSE(rings.move_adds(mesh, through, before[through.idx()], mesh.position(through)))
      << "the upper sheet is out of the rings' reach";
  ASSERT_GT(find_self_intersections(mesh).count(), pairs_before);

  EXPECT_EQ(revert_new_crossings(mesh, before), 1u);
  EXPECT_EQ(mesh.position(through), before[through.idx()]);
  EXPECT_EQ(mesh.position(harmless), Vec3(2, 4, 0.1));
  EXPECT_EQ(mesh.position(old_crossing), Vec3(2.6, 1.2, 0.5));
  EXPECT_EQ(find_self_intersections(mesh).count(), pairs_before);
}

}  // namespace
}  // namespace evenmesh
