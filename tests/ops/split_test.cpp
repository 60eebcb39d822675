#include "engine/ops/split.h"

#include "engine/mesh/topology.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

using test::make_mesh;

TEST(Split, InteriorEdgeMakesFourTriangles) {
  Mesh mesh = make_mesh(test::grid(3, 3));
  const VertexId a(5), b(10);  // the interior diagonal of the centre square
  const HalfedgeId h = mesh.find_halfedge(a, b);
  ASSERT_TRUE(h.valid());
  ASSERT_FALSE(mesh.is_boundary(h));
  const VertexId c = mesh.opposite_vertex(h), d = mesh.opposite_vertex(mesh.opposite(h));
  const int vc = mesh.valence(c), vd = mesh.valence(d);
  const Vec3 p = 0.5 * (mesh.position(a) + mesh.position(b));

  std::vector<VertexId> footprint;
  split_footprint(mesh, h, footprint);
  EXPECT_EQ(footprint, (std::vector<VertexId>{a, b, c, d}));

  const VertexId v = split_edge(mesh, h, p);
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.num_vertices(), 17u);
  EXPECT_EQ(mesh.num_faces(), 20u);
  EXPECT_EQ(mesh.position(v), p);
  EXPECT_EQ(mesh.valence(v), 4);
  EXPECT_EQ(mesh.valence(c), vc + 1);
  EXPECT_EQ(mesh.valence(d), vd + 1);
  EXPECT_EQ(mesh.from_vertex(h), a);
  EXPECT_EQ(mesh.to_vertex(h), v);
  EXPECT_FALSE(mesh.find_edge(a, b).valid());
  EXPECT_TRUE(mesh.find_edge(v, b).valid());
  EXPECT_FALSE(mesh.is_boundary(v));
}

TEST(Split, BoundaryEdgeMakesTwoTriangles) {
  Mesh mesh = make_mesh(test::grid(3, 3));
  const HalfedgeId h = mesh.find_halfedge(VertexId(1), VertexId(2));
  ASSERT_TRUE(h.valid());
  ASSERT_TRUE(mesh.is_boundary(h));
  const VertexId v = split_edge(mesh, h, Vec3(1.5, 0, 0));
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.num_faces(), 19u);
  EXPECT_TRUE(mesh.is_boundary(v));
  EXPECT_EQ(mesh.valence(v), 3);
  const auto loops = boundary_loops(mesh);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 13u);
}

TEST(Split, EveryEdgeOfASphereInTurn) {
  Mesh mesh = make_mesh(test::icosphere(1));
  std::vector<HalfedgeId> edges;
  for (std::uint32_t h = 0; h < mesh.halfedge_capacity(); ++h)
    if (mesh.is_edge_representative(HalfedgeId(h))) edges.push_back(HalfedgeId(h));
  for (HalfedgeId h : edges) {
    const Vec3 p = 0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h)));
    split_edge(mesh, h, p);
    ASSERT_MESH_VALID(mesh);
  }
  EXPECT_EQ(mesh.num_faces(), 80u + 2 * edges.size());
  EXPECT_EQ(summarize_topology(mesh).genus, 0);
}

TEST(Split, BothHalvesKeepTheEdgeFlags) {
  Mesh mesh = make_mesh(test::grid(2, 2));
  const HalfedgeId h = mesh.find_halfedge(VertexId(0), VertexId(4));
  mesh.set_edge_flags(h, kEdgeFeature);
  const VertexId v = split_edge(mesh, h, Vec3(0.5, 0.5, 0));
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(mesh.halfedge_flags(mesh.find_halfedge(VertexId(0), v)), kEdgeFeature);
  EXPECT_EQ(mesh.halfedge_flags(mesh.find_halfedge(v, VertexId(4))), kEdgeFeature);
  EXPECT_EQ(mesh.halfedge_flags(mesh.find_halfedge(v, VertexId(1))), 0);
}

TEST(Split, PreallocatedIdsAreUsed) {
  Mesh mesh = make_mesh(test::grid(2, 2));
  const SplitIds ids{mesh.add_vertices(1), mesh.add_faces(2), FaceId(mesh.face_capacity() - 1)};
  const HalfedgeId h = mesh.find_halfedge(VertexId(0), VertexId(4));
  EXPECT_EQ(split_edge(mesh, h, Vec3(0.5, 0.5, 0), ids), ids.vertex);
  EXPECT_MESH_VALID(mesh);
}

}  // namespace
}  // namespace evenmesh
