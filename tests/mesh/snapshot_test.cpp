#include "engine/mesh/snapshot.h"

#include "engine/mesh/build.h"
#include "engine/ops/collapse.h"
#include "engine/ops/split.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

using test::make_mesh;

/// Same live elements in the same order, same corners, positions and flags (vertex halfedges may differ).
void expect_same_surface(const Mesh& expected, const Mesh& actual) {
  ASSERT_EQ(expected.num_vertices(), actual.num_vertices());
  ASSERT_EQ(expected.num_faces(), actual.num_faces());
  ASSERT_FALSE(actual.has_garbage());
  ASSERT_FALSE(expected.has_garbage());
  for (std::uint32_t v = 0; v < expected.vertex_capacity(); ++v) {
    EXPECT_EQ(expected.position(VertexId(v)), actual.position(VertexId(v))) << "vertex " << v;
    EXPECT_EQ(expected.vertex_flags(VertexId(v)), actual.vertex_flags(VertexId(v))) << "vertex " << v;
  }
  const auto ce = expected.corner_vertices(), ca = actual.corner_vertices();
  ASSERT_EQ(ce.size(), ca.size());
  for (std::size_t k = 0; k < ce.size(); ++k) {
    EXPECT_EQ(ce[k], ca[k]) << "corner " << k;
    EXPECT_EQ(expected.halfedge_flags(HalfedgeId(std::uint32_t(k))),
              actual.halfedge_flags(HalfedgeId(std::uint32_t(k))));
  }
}

TEST(MeshSnapshot, RestoresACleanMeshExactly) {
  const Mesh mesh = make_mesh(test::torus(12, 9));
  const MeshSnapshot snapshot(mesh);
  EXPECT_EQ(snapshot.num_vertices(), mesh.num_vertices());
  EXPECT_EQ(snapshot.num_faces(), mesh.num_faces());
  const Mesh restored = snapshot.restore();
  ASSERT_MESH_VALID(restored);
  expect_same_surface(mesh, restored);
}

TEST(MeshSnapshot, SkipsTombstonesLikeCompactAndKeepsFlags) {
  Mesh mesh = make_mesh(test::grid(8, 6));  // with a boundary
  split_edge(mesh, HalfedgeId(4), Vec3(0.3, 0.2, 0.1));
  ASSERT_TRUE(collapse_edge(mesh, mesh.find_edge(VertexId(20), VertexId(21)), Vec3(3.5, 2.0, 0.0)).valid());
  ASSERT_TRUE(mesh.has_garbage());
  mesh.set_vertex_flags(VertexId(30), kVertexLocked | kVertexFeature);
  mesh.set_edge_flags(mesh.find_edge(VertexId(10), VertexId(11)), kEdgeFeature);

  const MeshSnapshot snapshot(mesh);
  Mesh compacted = mesh;
  compacted.compact();
  const Mesh restored = snapshot.restore();
  ASSERT_MESH_VALID(restored);
  expect_same_surface(compacted, restored);
}

TEST(MeshSnapshot, IsSmallerThanTheMesh) {
  const Mesh mesh = make_mesh(test::icosphere(5));
  const MeshSnapshot snapshot(mesh);
  // Positions and corners only: 24 bytes per vertex and 12 per face against about 85 bytes per vertex.
  EXPECT_LT(snapshot.memory_bytes(), mesh.memory_bytes() * 6 / 10);
  EXPECT_TRUE(MeshSnapshot().empty());
  EXPECT_EQ(MeshSnapshot().restore().num_faces(), 0u);
}

}  // namespace
}  // namespace evenmesh
