#include "engine/smooth/tangential.h"

#include "engine/core/parallel.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <random>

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

}  // namespace
}  // namespace evenmesh
