#include "engine/ops/collapse.h"

#include "engine/mesh/topology.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace evenmesh {
namespace {

using test::make_mesh;

/// Two pyramids on an n-gon: poles 0 and 1, equator 2..n+1.
TriangleSoup bipyramid(int n) {
  TriangleSoup s;
  s.positions = {{0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < n; ++i) {
    const double u = 2 * 3.141592653589793 * i / n;
    s.positions.emplace_back(std::cos(u), std::sin(u), 0);
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = 2 + i, b = 2 + (i + 1) % n;
    s.triangles.push_back({0, a, b});
    s.triangles.push_back({1, b, a});
  }
  return s;
}

TEST(Collapse, InteriorEdgeRemovesTwoFaces) {
  Mesh mesh = make_mesh(test::icosphere(2));
  const HalfedgeId h(0);
  const VertexId b = mesh.to_vertex(h);
  ASSERT_TRUE(can_collapse(mesh, h));
  const Vec3 p = 0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(b));
  EXPECT_TRUE(collapse_keeps_geometry(mesh, h, p, 0.0));
  EXPECT_EQ(collapse_edge(mesh, h, p), b);
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.num_vertices(), 161u);
  EXPECT_EQ(mesh.num_faces(), 318u);
  EXPECT_EQ(mesh.num_edges(), 477u);
  EXPECT_EQ(mesh.position(b), p);
  mesh.compact();
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(summarize_topology(mesh).genus, 0);
}

TEST(Collapse, FootprintIsTheClosedOneRingOfTheEdge) {
  const Mesh mesh = make_mesh(test::grid(4, 4));
  const HalfedgeId h = mesh.find_halfedge(VertexId(6), VertexId(12));
  std::vector<VertexId> fp;
  collapse_footprint(mesh, h, fp);
  std::sort(fp.begin(), fp.end());
  fp.erase(std::unique(fp.begin(), fp.end()), fp.end());
  EXPECT_EQ(fp.size(), 10u);  // the edge's endpoints and the 8 lattice vertices around them
}

TEST(Collapse, LinkConditionRejectsExtraCommonNeighbours) {
  const Mesh mesh = make_mesh(bipyramid(3));
  // An equator edge: its endpoints share the third equator vertex besides the two poles.
  const HalfedgeId h = mesh.find_halfedge(VertexId(2), VertexId(3));
  ASSERT_TRUE(h.valid());
  EXPECT_FALSE(can_collapse(mesh, h));
  // On a square bipyramid an equator edge is collapsible (the octahedron).
  const Mesh octa = make_mesh(bipyramid(4));
  EXPECT_TRUE(can_collapse(octa, octa.find_halfedge(VertexId(2), VertexId(3))));
}

TEST(Collapse, TetrahedronIsNeverCollapsed) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const Mesh mesh = make_mesh(s);
  ASSERT_MESH_VALID(mesh);
  for (std::uint32_t h = 0; h < mesh.halfedge_capacity(); ++h) EXPECT_FALSE(can_collapse(mesh, HalfedgeId(h)));
}

TEST(Collapse, BoundaryRules) {
  Mesh mesh = make_mesh(test::grid(3, 3));
  // Interior edge joining two boundary vertices: the diagonal of the square at corner (2, 0).
  const HalfedgeId chord = mesh.find_edge(VertexId(2), VertexId(7));
  ASSERT_TRUE(chord.valid());
  EXPECT_TRUE(mesh.is_boundary(VertexId(2)) && mesh.is_boundary(VertexId(7)));
  EXPECT_FALSE(mesh.is_boundary(chord));
  EXPECT_FALSE(can_collapse(mesh, chord));
  EXPECT_FALSE(can_collapse(mesh, mesh.opposite(chord)));
  // A lone triangle: every edge has both other edges on the boundary.
  TriangleSoup tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  const Mesh single = make_mesh(tri);
  for (std::uint32_t h = 0; h < 3; ++h) EXPECT_FALSE(can_collapse(single, HalfedgeId(h)));

  // A boundary edge collapses along the boundary.
  const HalfedgeId b = mesh.find_halfedge(VertexId(1), VertexId(2));
  ASSERT_TRUE(can_collapse(mesh, b));
  collapse_edge(mesh, b, Vec3(1.5, 0, 0));
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.num_faces(), 17u);
  EXPECT_TRUE(mesh.is_boundary(VertexId(2)));
  EXPECT_EQ(boundary_loops(mesh)[0].size(), 11u);

  // An interior vertex collapsed into a boundary vertex.
  Mesh m2 = make_mesh(test::grid(3, 3));
  const HalfedgeId in = m2.find_halfedge(VertexId(5), VertexId(1));
  ASSERT_TRUE(in.valid());
  ASSERT_TRUE(can_collapse(m2, in));
  collapse_edge(m2, in, m2.position(VertexId(1)));
  ASSERT_MESH_VALID(m2);
  EXPECT_EQ(boundary_loops(m2)[0].size(), 12u);
}

TEST(Collapse, GeometricGuardCatchesFoldOvers) {
  const Mesh mesh = make_mesh(test::grid(4, 4));
  const HalfedgeId h = mesh.find_halfedge(VertexId(6), VertexId(12));
  ASSERT_TRUE(can_collapse(mesh, h));
  EXPECT_TRUE(collapse_keeps_geometry(mesh, h, Vec3(1.5, 1.5, 0), 1e-12));
  EXPECT_FALSE(collapse_keeps_geometry(mesh, h, Vec3(5, 5, 0), 1e-12));  // far outside the ring
  // On top of vertex 13, a neighbour of b only: the faces (12, 13, x) degenerate.
  EXPECT_FALSE(collapse_keeps_geometry(mesh, h, mesh.position(VertexId(13)), 1e-12));
}

TEST(Collapse, TurnGuardRefusesCollapsesThatTiltFaces) {
  const Mesh mesh = make_mesh(test::grid(4, 4));
  const HalfedgeId h = mesh.find_halfedge(VertexId(6), VertexId(12));
  const double cos30 = std::cos(30 * std::numbers::pi / 180);
  // Lifted by 0.1 the surviving faces tilt by under 15 degrees; by 0.8, by more than 45.
  EXPECT_TRUE(collapse_keeps_geometry(mesh, h, Vec3(1.5, 1.5, 0.1), 1e-12, cos30));
  EXPECT_FALSE(collapse_keeps_geometry(mesh, h, Vec3(1.5, 1.5, 0.8), 1e-12, cos30));
  EXPECT_TRUE(collapse_keeps_geometry(mesh, h, Vec3(1.5, 1.5, 0.8), 1e-12));  // no turn limit
}

TEST(Collapse, CollapseEveryOtherEdgeUntilStuck) {
  Mesh mesh = make_mesh(test::torus(12, 9));
  int collapsed = 0;
  for (std::uint32_t h = 0; h < mesh.halfedge_capacity(); ++h) {
    const HalfedgeId hh(h);
    if (mesh.is_deleted(hh) || !can_collapse(mesh, hh)) continue;
    collapse_edge(mesh, hh, mesh.position(mesh.to_vertex(hh)));
    ++collapsed;
    ASSERT_MESH_VALID(mesh);
  }
  EXPECT_GT(collapsed, 20);
  mesh.compact();
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(summarize_topology(mesh).genus, 1);
}

}  // namespace
}  // namespace evenmesh
