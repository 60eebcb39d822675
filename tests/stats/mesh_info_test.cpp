// The bundled meshes load with the counts the developer mesh set lists for them, broken ones included.
#include "engine/stats/mesh_info.h"

#include "engine/io/mesh_io.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

MeshInfo info_of(const char* name) { return describe_mesh(read_mesh(test::data_dir() / name).soup); }

TEST(MeshInfo, BunnyDropsItsUnreferencedVerticesAndKeepsFiveHoles) {
  const MeshInfo i = info_of("bunny.ply");
  ASSERT_TRUE(i.manifold) << i.build_error;
  EXPECT_EQ(i.soup.vertices, 35947u);
  EXPECT_EQ(i.soup.unreferenced_vertices.count, 1113u);
  EXPECT_EQ(i.build.dropped_unreferenced_vertices, 1113u);
  EXPECT_EQ(i.topology.vertices, 34834u);
  EXPECT_EQ(i.topology.faces, 69451u);
  EXPECT_EQ(i.topology.boundary_loops, 5u);
  EXPECT_EQ(i.topology.boundary_edges, 223u);
  EXPECT_EQ(i.topology.genus, 0);
  EXPECT_NEAR(i.edge_lengths.mean, 0.001471, 5e-7);
  EXPECT_NEAR(i.soup.bbox_diagonal, 0.2502, 5e-5);
}

TEST(MeshInfo, RockerArmIsClosedGenusOne) {
  const MeshInfo i = info_of("rocker-arm.ply");
  ASSERT_TRUE(i.manifold) << i.build_error;
  EXPECT_EQ(i.topology.vertices, 10044u);
  EXPECT_EQ(i.topology.faces, 20088u);
  EXPECT_EQ(i.topology.boundary_loops, 0u);
  EXPECT_EQ(i.topology.genus, 1);
  EXPECT_NEAR(i.edge_lengths.mean, 0.0120, 5e-5);
}

TEST(MeshInfo, FertilityAndCamelhead) {
  const MeshInfo f = info_of("fertility.off");
  ASSERT_TRUE(f.manifold);
  EXPECT_EQ(f.topology.genus, 4);
  EXPECT_EQ(f.topology.faces, 9000u);
  const MeshInfo c = info_of("camelhead.off");  // CRLF line endings
  ASSERT_TRUE(c.manifold);
  EXPECT_EQ(c.topology.vertices, 11381u);
  EXPECT_EQ(c.topology.faces, 22704u);
  EXPECT_EQ(c.topology.boundary_loops, 1u);
  EXPECT_EQ(c.topology.genus, 0);
}

TEST(MeshInfo, BeetleIsReportedNotCrashedOn) {
  const MeshInfo i = info_of("beetle.obj");
  EXPECT_FALSE(i.manifold);
  EXPECT_NE(i.build_error.find("not a 2-manifold"), std::string::npos) << i.build_error;
  EXPECT_EQ(i.soup.vertices, 1148u);
  EXPECT_EQ(i.soup.faces, 2053u);
  EXPECT_EQ(i.soup.non_manifold_edges.count, 47u);
  EXPECT_EQ(i.soup.non_manifold_vertices.count, 45u);
  EXPECT_EQ(i.soup.boundary_loops, 23u);
  EXPECT_EQ(i.soup.components, 2u);
  EXPECT_NEAR(i.edge_lengths.mean, 0.02808, 5e-5);
}

}  // namespace
}  // namespace evenmesh
