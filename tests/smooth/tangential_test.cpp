#include "engine/smooth/tangential.h"

#include "engine/core/parallel.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace evenmesh {
namespace {

TEST(TangentialSmoothing, PerturbedPlanarGridStaysPlanarWithItsBoundaryFixed) {
  const TriangleSoup soup = test::jittered_grid(30, 0.3, 1);
  for (int k = 1; k <= 3; ++k) {
    Mesh mesh = test::make_mesh(soup);
    const double std_before = edge_length_stats(mesh, 0, 1e9).std_dev;
    SmoothingScratch scratch;
    tangential_smoothing(mesh, k, {}, scratch);
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
      EXPECT_EQ(mesh.position(VertexId(v)).z(), 0.0);
      if (mesh.is_boundary(VertexId(v))) {
        EXPECT_EQ(mesh.position(VertexId(v)), soup.positions[v]);
      }
    }
    EXPECT_LT(edge_length_stats(mesh, 0, 1e9).std_dev, std_before) << "k = " << k;
  }
}

TEST(TangentialSmoothing, DisplacementIsTangential) {
  // On a sphere the filter may only slide vertices along the tangent plane: each displacement is
  // orthogonal to the vertex normal taken before the move.
  const TriangleSoup soup = test::icosphere(3);
  Mesh mesh = test::make_mesh(soup);
  SmoothingScratch scratch;
  tangential_smoothing(mesh, 2, {}, scratch);
  const auto& normals = scratch.normals;  // the normals used in the (single) sweep
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    const Vec3 d = mesh.position(VertexId(v)) - soup.positions[v];
    EXPECT_NEAR(d.dot(normals[v]), 0.0, 1e-12);
  }
}

TEST(TangentialSmoothing, RegularLatticeIsAFixedPoint) {
  // Interior vertices whose k-ring is a full regular ring do not move (the centroid is the vertex).
  Mesh mesh = test::make_mesh(test::grid(10, 10));
  SmoothingScratch scratch;
  tangential_smoothing(mesh, 2, {}, scratch);
  for (int j = 2; j <= 8; ++j)
    for (int i = 2; i <= 8; ++i) {
      const Vec3& p = mesh.position(VertexId(std::uint32_t(j * 11 + i)));
      EXPECT_NEAR(p.x(), i, 1e-12);
      EXPECT_NEAR(p.y(), j, 1e-12);
    }
}

TEST(TangentialSmoothing, SameResultForAnyThreadCount) {
  const TriangleSoup soup = test::jittered_grid(40, 0.3, 2);
  auto run = [&](int threads) {
    Mesh mesh = test::make_mesh(soup);
    SmoothingScratch scratch;
    run_with_threads(threads, [&] { tangential_smoothing(mesh, 3, {}, scratch); });
    return std::vector<Vec3>(mesh.positions().begin(), mesh.positions().end());
  };
  const auto one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);
}

/// A 12 x 8 grid folded along its middle row (j = 4) into a slit: the rows below rise as one wall at
/// y = -gap/2, the rows above as the other at y = +gap/2, twice as steeply (so the vertex normals on the
/// floor lean and the filter has a tangential component there). With bend = false the rows above j = 4 go
/// up at a right angle instead: an L-shaped crease.
TriangleSoup folded_grid(double gap, bool slit) {
  TriangleSoup soup = test::grid(12, 8);
  for (Vec3& p : soup.positions) {
    const double i = p.x(), j = p.y() - 4;
    if (slit)
      p = j == 0 ? Vec3(i, 0, 0) : j < 0 ? Vec3(i, -gap / 2, -j) : Vec3(i, gap / 2, 2 * j);
    else
      p = j <= 0 ? Vec3(i, j, 0) : Vec3(i, 0, j);
  }
  return soup;
}

SmoothingOptions fold_damping(double start, double end) {
  SmoothingOptions o;
  o.fold_damping_start = start;
  o.fold_damping_end = end;
  return o;
}

// A feature vertex where its curve turns a right angle (a turn left unlocked) slides along the curve, not
// along the chord between its curve neighbours: the chord's step took it off both legs, out of the
// projection's reach of the input's crease.
TEST(TangentialSmoothing, AFeatureVertexAtASharpTurnStaysOnItsCurve) {
  Mesh mesh = test::make_mesh(test::grid(10, 10));
  const auto at = [](int i, int j) { return VertexId(std::uint32_t(j * 11 + i)); };
  // An L along the lattice: (2,5) .. (5,5), then down to (5,2); the neighbour before the turn moved to
  // x = 3.5, so that the turn's two curve neighbours are 1.5 and 1 away.
  const std::vector<VertexId> path{at(2, 5), at(3, 5), at(4, 5), at(5, 5), at(5, 4), at(5, 3), at(5, 2)};
  mesh.position(at(4, 5)) = Vec3(3.5, 5, 0);
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const HalfedgeId h = mesh.find_halfedge(path[k], path[k + 1]);
    ASSERT_TRUE(h.valid());
    mesh.set_edge_flags(h, kEdgeFeature);
  }
  for (VertexId v : path) mesh.set_vertex_flags(v, kVertexFeature);
  mesh.set_vertex_flags(path.front(), kVertexFeature | kVertexLocked);
  mesh.set_vertex_flags(path.back(), kVertexFeature | kVertexLocked);
  SmoothingOptions options;
  options.lambda = 1;
  SmoothingScratch scratch;
  tangential_smoothing(mesh, 1, options, scratch);
  // The middle of the path (arc length 2.5 from either end) lies 0.25 before the turn on the first leg.
  const Vec3& turn = mesh.position(at(5, 5));
  EXPECT_NEAR(turn.x(), 4.75, 1e-12);
  EXPECT_EQ(turn.y(), 5.0);
  EXPECT_EQ(turn.z(), 0.0);
  // A straight stretch is smoothed as before: (3,5) between (2,5) and (3.5,5) goes to their middle.
  EXPECT_NEAR(mesh.position(at(3, 5)).x(), 2.75, 1e-12);
  EXPECT_EQ(mesh.position(at(3, 5)).y(), 5.0);
}

TEST(TangentialSmoothing, FoldDampingHoldsTheFloorOfASlit) {
  // The floor row of a slit 0.2 wide: its neighbours on the walls rise at about 80 degrees on both sides.
  const TriangleSoup soup = folded_grid(0.2, true);
  double moved_undamped = 0;
  for (const bool damped : {false, true}) {
    Mesh mesh = test::make_mesh(soup);
    SmoothingScratch scratch;
    tangential_smoothing(mesh, 2, damped ? fold_damping(35, 70) : fold_damping(90, 90), scratch);
    for (int i = 1; i < 12; ++i) {
      const std::uint32_t v = 4 * 13 + i;
      const double moved = (mesh.position(VertexId(v)) - soup.positions[v]).norm();
      if (damped)
        EXPECT_EQ(moved, 0.0) << "floor vertex " << i;
      else
        moved_undamped = std::max(moved_undamped, moved);
    }
  }
  EXPECT_GT(moved_undamped, 0.1) << "the paper's filter slides the floor up a wall (the case damping is for)";
}

TEST(TangentialSmoothing, FoldDampingLeavesSheetsAndRightAnglesAlone) {
  // A jittered plane and a right-angled crease: no two neighbours rise by more than 50 degrees on opposite
  // sides of a vertex, so the damped filter gives the paper's result bit for bit.
  for (const TriangleSoup& soup : {test::jittered_grid(20, 0.3, 3), folded_grid(0, false)}) {
    Mesh plain = test::make_mesh(soup), damped = test::make_mesh(soup);
    SmoothingScratch a, b;
    tangential_smoothing(plain, 2, fold_damping(90, 90), a);  // off: the paper's filter
    tangential_smoothing(damped, 2, fold_damping(50, 80), b);
    for (std::uint32_t v = 0; v < plain.vertex_capacity(); ++v)
      EXPECT_EQ(plain.position(VertexId(v)), damped.position(VertexId(v))) << "vertex " << v;
  }
}

}  // namespace
}  // namespace evenmesh
