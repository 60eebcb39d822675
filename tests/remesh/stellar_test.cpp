#include "engine/remesh/stellar.h"

#include "engine/core/parallel.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

namespace evenmesh {
namespace {

using test::make_mesh;

TriangleSoup one_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  TriangleSoup s;
  s.positions = {a, b, c};
  s.triangles = {{0, 1, 2}};
  return s;
}

TEST(Stellar, MarkingSkipsEdgesWithBothEndpointsMarked) {
  // Every side of the triangle is long. The first split marks a, b, c and the new vertex, so the two other
  // sides have both endpoints marked and are skipped.
  const TriangleSoup tri = one_triangle({0, 0, 0}, {4, 0, 0}, {1.9, 3.6, 0});
  Mesh mesh = make_mesh(tri);
  StellarOptions options;
  options.marking = MarkPolicy::kChangedStars;
  const StellarPassStats s = stellar_operations(mesh, 0.5, 1.0, options, BoundaryMode::kResample);
  EXPECT_EQ(s.candidates, 3u);
  EXPECT_EQ(s.splits, 1u);
  EXPECT_MESH_VALID(mesh);

  // Marking only the endpoints lets the second side through; the third then has both endpoints marked.
  Mesh m2 = make_mesh(tri);
  options.marking = MarkPolicy::kEndpoints;
  EXPECT_EQ(stellar_operations(m2, 0.5, 1.0, options, BoundaryMode::kResample).splits, 2u);
  EXPECT_MESH_VALID(m2);

  // The default marks a split's endpoints only, like kEndpoints (c, opposite the first split, stays free).
  Mesh m3 = make_mesh(tri);
  options.marking = MarkPolicy::kSplitEndpoints;
  EXPECT_EQ(stellar_operations(m3, 0.5, 1.0, options, BoundaryMode::kResample).splits, 2u);
  EXPECT_MESH_VALID(m3);
}

TEST(Stellar, TheMostDeviatingEdgeGoesFirst) {
  // Sides 4.0 (a-b), about 4.08 (b-c) and 3.4 (c-a): b-c deviates most from the target and is split.
  // Marking every changed star stops the pass after that first split.
  Mesh mesh = make_mesh(one_triangle({0, 0, 0}, {4, 0, 0}, {1.0, 3.25, 0}));
  const double bc = (Vec3(4, 0, 0) - Vec3(1.0, 3.25, 0)).norm();
  ASSERT_GT(bc, 4.0);
  StellarOptions options;
  options.marking = MarkPolicy::kChangedStars;
  stellar_operations(mesh, 0.5, 1.0, options, BoundaryMode::kResample);
  ASSERT_EQ(mesh.num_vertices(), 4u);
  const Vec3 v = mesh.position(VertexId(3));
  // The new vertex lies on segment b-c.
  const Vec3 b(4, 0, 0), c(1.0, 3.25, 0);
  EXPECT_NEAR((v - b).norm() + (v - c).norm(), bc, 1e-9);
}

TEST(Stellar, FixedBoundaryIsNeverSplit) {
  Mesh mesh = make_mesh(one_triangle({0, 0, 0}, {4, 0, 0}, {1.9, 3.6, 0}));
  EXPECT_EQ(stellar_operations(mesh, 0.5, 1.0, {}, BoundaryMode::kFixed).splits, 0u);
}

TEST(Stellar, SplitsOnlyWhenEverythingIsLong) {
  Mesh mesh = make_mesh(test::grid(6, 6));
  StellarOptions options;
  options.marking = MarkPolicy::kChangedStars;
  const StellarPassStats s = stellar_operations(mesh, 0.3, 0.45, options, BoundaryMode::kResample);
  EXPECT_MESH_VALID(mesh);
  EXPECT_EQ(s.collapses, 0u);
  // Each split marks the four vertices of its rhombus, which blocks the edges among them: on the lattice
  // about one edge in eight gets split in a pass.
  EXPECT_GT(s.splits, 10u);
  EXPECT_GT(s.rounds, 1u);
  EXPECT_EQ(mesh.num_vertices(), 49u + s.splits);
  for (const Vec3& p : mesh.positions()) EXPECT_EQ(p.z(), 0.0);  // new vertices lie on the split edges
  EXPECT_EQ(boundary_loops(mesh).size(), 1u);
}

TEST(Stellar, CollapsesKeepTheBoundaryWhereItWas) {
  Mesh mesh = make_mesh(test::grid(8, 8));
  const StellarPassStats s = stellar_operations(mesh, 2.0, 3.0, {}, BoundaryMode::kResample);
  EXPECT_GT(s.collapses, 5u);
  EXPECT_EQ(s.splits, 0u);
  mesh.compact();
  EXPECT_MESH_VALID(mesh);
  const auto loops = boundary_loops(mesh);
  ASSERT_EQ(loops.size(), 1u);
  for (const auto& h : loops[0]) {
    const Vec3& p = mesh.position(mesh.from_vertex(h));
    const bool on_square = p.x() == 0 || p.x() == 8 || p.y() == 0 || p.y() == 8;
    EXPECT_TRUE(on_square) << p.transpose();
  }
  EXPECT_EQ(summarize_topology(mesh).genus, 0);
}

TEST(Stellar, SameResultForAnyThreadCount) {
  TriangleSoup soup = test::icosphere(3);
  // Make the lengths uneven so that both splits and collapses happen.
  for (auto& p : soup.positions) p *= 1.0 + 0.3 * p.x();
  auto run = [&](int threads) {
    Mesh mesh = make_mesh(soup);
    run_with_threads(threads, [&] { stellar_operations(mesh, 0.09, 0.14, {}, BoundaryMode::kResample); });
    mesh.compact();
    return mesh;
  };
  const Mesh one = run(1);
  EXPECT_MESH_VALID(one);
  for (int threads : {2, 3, 8}) {
    const Mesh other = run(threads);
    ASSERT_EQ(other.num_vertices(), one.num_vertices()) << threads;
    EXPECT_TRUE(
        std::equal(one.corner_vertices().begin(), one.corner_vertices().end(), other.corner_vertices().begin()));
    EXPECT_TRUE(std::equal(one.positions().begin(), one.positions().end(), other.positions().begin()));
  }
}

// The caller's mean edge length only spares the pass measuring it: where 2·mi is above m the centre is m
// either way, and a hint that does not show that (here a mesh coarse for its interval, and a hint far too
// small) is measured again. Same mesh, same intervals, with and without the hint.
TEST(Stellar, AMeanHintGivesTheSameResult) {
  TriangleSoup soup = test::icosphere(3);
  for (auto& p : soup.positions) p *= 1.0 + 0.3 * p.x();
  for (const auto& [emin, emax] : {std::pair{0.09, 0.14}, std::pair{0.3, 0.45}}) {
    const Mesh start = make_mesh(soup);
    const double mean = mean_edge_length(start);
    for (const double hint : {mean, 1e-3 * mean}) {
      Mesh plain = start, hinted = start;
      const StellarPassStats a = stellar_operations(plain, emin, emax, {}, BoundaryMode::kResample);
      const StellarPassStats b = stellar_operations(hinted, emin, emax, {}, BoundaryMode::kResample, hint);
      EXPECT_EQ(a.center, b.center) << emin << " " << hint;
      EXPECT_EQ(a.eimin, b.eimin);
      EXPECT_EQ(a.eimax, b.eimax);
      EXPECT_EQ(a.splits, b.splits);
      EXPECT_EQ(a.collapses, b.collapses);
      plain.compact();
      hinted.compact();
      EXPECT_TRUE(std::equal(plain.positions().begin(), plain.positions().end(), hinted.positions().begin()));
      EXPECT_TRUE(
          std::equal(plain.corner_vertices().begin(), plain.corner_vertices().end(), hinted.corner_vertices().begin()));
    }
  }
}

}  // namespace
}  // namespace evenmesh
