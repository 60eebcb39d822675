// The fold guard of the iterations (engine/remesh/fold_guard.h): moves that fold an edge are undone, the
// others kept, and folds the mesh had before are not the guard's business.
#include "engine/remesh/fold_guard.h"

#include "engine/remesh/features.h"

#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace evenmesh {
namespace {

std::vector<Vec3> positions_of(const Mesh& mesh) { return {mesh.positions().begin(), mesh.positions().end()}; }

TEST(FoldGuard, UndoesTheMovesThatFoldAndKeepsTheOthers) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const std::vector<Vec3> before = positions_of(mesh);
  const VertexId spike(3 * 7 + 3), across(2 * 7 + 2), gentle(5 * 7 + 1), slid(1 * 7 + 5);
  mesh.position(spike) += Vec3(0, 0, 3);       // its faces stand up: 90 degrees and more from their neighbours
  mesh.position(across) += Vec3(1.6, 0.2, 0);  // over its neighbour: faces inverted in the plane
  mesh.position(gentle) += Vec3(0, 0, 0.1);    // a few degrees
  mesh.position(slid) += Vec3(0.2, -0.1, 0);   // in the plane, nothing inverted
  std::vector<std::uint32_t> restored;
  const std::size_t n = undo_folding_moves(mesh, before, 90, 16, [&](std::uint32_t v) { restored.push_back(v); });
  EXPECT_EQ(n, restored.size());
  EXPECT_EQ(mesh.position(spike), before[spike.idx()]);
  EXPECT_EQ(mesh.position(across), before[across.idx()]);
  EXPECT_EQ(mesh.position(gentle), before[gentle.idx()] + Vec3(0, 0, 0.1));
  EXPECT_EQ(mesh.position(slid), before[slid.idx()] + Vec3(0.2, -0.1, 0));
  EXPECT_EQ(n, 2u) << "only the two folding vertices go back";
  // A tighter limit catches the gentle lift too.
  Mesh tight = test::make_mesh(test::grid(6, 6));
  tight.position(gentle) += Vec3(0, 0, 0.1);
  EXPECT_EQ(undo_folding_moves(tight, before, 2, 16), 1u);
  EXPECT_EQ(tight.position(gentle), before[gentle.idx()]);
}

TEST(FoldGuard, LeavesFoldsThatWereThereBefore) {
  // A grid bent by 120 degrees along x = 3: the edges on the bend turn by more than 90 degrees already.
  TriangleSoup soup = test::grid(6, 6);
  for (Vec3& p : soup.positions)
    if (p.x() > 3) p = Vec3(3 + (p.x() - 3) * -0.5, p.y(), (p.x() - 3) * 0.8660254037844386);
  Mesh mesh = test::make_mesh(soup);
  const std::vector<Vec3> before = positions_of(mesh);
  const VertexId on_bend(3 * 7 + 3);
  mesh.position(on_bend) += Vec3(0, 0.1, 0);  // along the bend: its edges stay as folded as they were
  EXPECT_EQ(undo_folding_moves(mesh, before, 90, 16), 0u);
  EXPECT_EQ(mesh.position(on_bend), before[on_bend.idx()] + Vec3(0, 0.1, 0));
}

// A crease of 89 degrees: a move that takes it past 90 degrees is a fold to the guard, unless the crease is
// a feature curve, which may turn by any angle (a 90-degree crease crosses 90 by rounding alone).
TEST(FoldGuard, LetsFeatureCreasesTurnPastTheLimit) {
  TriangleSoup soup = test::grid(6, 6);
  const double tilt = 89 * std::numbers::pi / 180;  // the wall rises from the floor along x = 3
  for (Vec3& p : soup.positions)
    if (p.x() > 3) p = Vec3(3 + (p.x() - 3) * std::cos(tilt), p.y(), (p.x() - 3) * std::sin(tilt));
  const VertexId on_crease(3 * 7 + 3);
  for (const bool feature : {false, true}) {
    Mesh mesh = test::make_mesh(soup);
    std::vector<HalfedgeId> crease;
    for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
      const HalfedgeId h(hi);
      if (!mesh.is_boundary(h) && mesh.is_edge_representative(h) && mesh.position(mesh.from_vertex(h)).x() == 3 &&
          mesh.position(mesh.to_vertex(h)).x() == 3 && mesh.position(mesh.from_vertex(h)).z() == 0 &&
          mesh.position(mesh.to_vertex(h)).z() == 0)
        crease.push_back(h);
    }
    ASSERT_EQ(crease.size(), 6u);
    if (feature)
      for (const HalfedgeId h : crease) mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) | kEdgeFeature));
    const std::vector<Vec3> before = positions_of(mesh);
    // Out along the crease's bisector or in: whichever sharpens it past 90 degrees.
    const auto sharpest = [&] {
      double most = 0;
      for (const HalfedgeId h : crease) most = std::max(most, dihedral_angle_deg(mesh, h));
      return most;
    };
    ASSERT_LT(sharpest(), 89.5);
    mesh.position(on_crease) += Vec3(0.1, 0, -0.1);
    if (sharpest() <= 90) mesh.position(on_crease) = before[on_crease.idx()] + Vec3(-0.1, 0, 0.1);
    ASSERT_GT(sharpest(), 90.5);
    const std::size_t restored = undo_folding_moves(mesh, before, 90, 16);
    if (feature) {
      EXPECT_EQ(restored, 0u);
      EXPECT_NE(mesh.position(on_crease), before[on_crease.idx()]);
    } else {
      EXPECT_EQ(restored, 1u);
      EXPECT_EQ(mesh.position(on_crease), before[on_crease.idx()]);
    }
  }
}

TEST(FoldGuard, RoundsReachTheNeighboursOfUndoneMoves) {
  // Two neighbours moved together so that only the pair folds: undoing the faces of each folded edge
  // returns both, whatever order the edges are found in.
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const std::vector<Vec3> before = positions_of(mesh);
  mesh.position(VertexId(3 * 7 + 3)) += Vec3(0, 0, 2);
  mesh.position(VertexId(3 * 7 + 4)) += Vec3(0, 0, 2);
  undo_folding_moves(mesh, before, 90, 16);
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) EXPECT_EQ(mesh.position(VertexId(v)), before[v]) << v;
}

}  // namespace
}  // namespace evenmesh
