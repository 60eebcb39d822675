#include "engine/ops/flip.h"

#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace evenmesh {
namespace {

using test::make_mesh;

TEST(Flip, ChangesValencesAndIsItsOwnInverse) {
  Mesh mesh = make_mesh(test::grid(4, 4));
  const VertexId a(6), b(12);
  const HalfedgeId h = mesh.find_halfedge(a, b);
  ASSERT_TRUE(h.valid());
  const VertexId c = mesh.opposite_vertex(h), d = mesh.opposite_vertex(mesh.opposite(h));
  const int va = mesh.valence(a), vb = mesh.valence(b), vc = mesh.valence(c), vd = mesh.valence(d);
  ASSERT_TRUE(can_flip(mesh, h));
  flip_edge(mesh, h);
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.valence(a), va - 1);
  EXPECT_EQ(mesh.valence(b), vb - 1);
  EXPECT_EQ(mesh.valence(c), vc + 1);
  EXPECT_EQ(mesh.valence(d), vd + 1);
  EXPECT_FALSE(mesh.find_edge(a, b).valid());
  const HalfedgeId cd = mesh.find_halfedge(c, d);
  ASSERT_TRUE(cd.valid());
  EXPECT_EQ(Mesh::prev(h), cd);
  flip_edge(mesh, cd);
  ASSERT_MESH_VALID(mesh);
  EXPECT_TRUE(mesh.find_edge(a, b).valid());
  EXPECT_EQ(mesh.valence(a), va);
}

TEST(Flip, Legality) {
  const Mesh grid = make_mesh(test::grid(2, 2));
  EXPECT_FALSE(can_flip(grid, grid.find_halfedge(VertexId(0), VertexId(1))));  // boundary
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const Mesh tetra = make_mesh(s);
  for (std::uint32_t h = 0; h < 12; ++h) EXPECT_FALSE(can_flip(tetra, HalfedgeId(h)));  // c-d exists

  Mesh feature = make_mesh(test::grid(2, 2));
  const HalfedgeId h = feature.find_halfedge(VertexId(0), VertexId(4));
  EXPECT_TRUE(can_flip(feature, h));
  feature.set_edge_flags(h, kEdgeFeature);
  EXPECT_FALSE(can_flip(feature, h));
}

TEST(Flip, GeometricGuardRejectsNonConvexQuads) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {2, 0, 0}, {1, 0.2, 0}, {1, -2, 0}};  // c is close to the edge: quad a,d,b,c dart
  s.triangles = {{0, 1, 2}, {1, 0, 3}};
  const Mesh mesh = make_mesh(s);
  const HalfedgeId h = mesh.find_halfedge(VertexId(0), VertexId(1));
  EXPECT_TRUE(can_flip(mesh, h));
  EXPECT_TRUE(flip_keeps_geometry(mesh, h, 1e-12));
  TriangleSoup dart = s;
  dart.positions[2] = {3, 0.2, 0};  // c beyond b: the flipped triangle (d, b, c) folds over
  const Mesh m2 = make_mesh(dart);
  EXPECT_FALSE(flip_keeps_geometry(m2, m2.find_halfedge(VertexId(0), VertexId(1)), 1e-12));
}

TEST(Flip, FoldGuardRefusesAFlipThatDigsAValley) {
  // a-b is a low ridge (its faces turn by 2·atan(h/1)); the flipped edge c-d runs along the valley between
  // a and b, whose faces turn by 2·atan(h/0.5): at h = 0.5, 53 against 90 degrees.
  TriangleSoup s;
  s.positions = {{0, 0, 0.5}, {1, 0, 0.5}, {0.5, 1, 0}, {0.5, -1, 0}};
  s.triangles = {{0, 1, 2}, {1, 0, 3}};
  const Mesh mesh = make_mesh(s);
  const HalfedgeId h = mesh.find_halfedge(VertexId(0), VertexId(1));
  ASSERT_TRUE(flip_keeps_geometry(mesh, h, 1e-12));  // the older guard lets it through
  EXPECT_TRUE(flip_adds_fold(mesh, h, std::cos(60 * std::numbers::pi / 180)));
  EXPECT_FALSE(flip_adds_fold(mesh, h, std::cos(100 * std::numbers::pi / 180)));
  // An edge folded before may stay folded: the same quad the other way round (flip c-d back to a-b) at 45.
  Mesh flipped = make_mesh(s);
  flip_edge(flipped, flipped.find_halfedge(VertexId(0), VertexId(1)));
  EXPECT_FALSE(
      flip_adds_fold(flipped, flipped.find_halfedge(VertexId(2), VertexId(3)), std::cos(45 * std::numbers::pi / 180)));
  // A flat quad never folds.
  const Mesh flat = make_mesh(test::grid(2, 2));
  for (std::uint32_t hi = 0; hi < flat.halfedge_capacity(); ++hi) {
    if (!flat.is_boundary(HalfedgeId(hi))) {
      EXPECT_FALSE(flip_adds_fold(flat, HalfedgeId(hi), 0.99)) << "halfedge " << hi;
    }
  }
}

TEST(Flip, BoundaryHalfedgesSurviveAFlipNextToTheBoundary) {
  Mesh mesh = make_mesh(test::grid(1, 1));  // two triangles, a square with its diagonal
  const HalfedgeId h = mesh.find_halfedge(VertexId(0), VertexId(3));
  ASSERT_TRUE(h.valid());
  ASSERT_TRUE(can_flip(mesh, h));
  flip_edge(mesh, h);
  ASSERT_MESH_VALID(mesh);
  EXPECT_TRUE(mesh.find_edge(VertexId(1), VertexId(2)).valid());
}

}  // namespace
}  // namespace evenmesh
