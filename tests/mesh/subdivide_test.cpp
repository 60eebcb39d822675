#include "engine/mesh/subdivide.h"

#include "engine/core/parallel.h"
#include "engine/mesh/topology.h"
#include "engine/ops/collapse.h"
#include "engine/stats/quality.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

namespace evenmesh {
namespace {

using test::make_mesh;

/// The vertex ids of face f, in its corner order.
std::array<std::uint32_t, 3> corners_of(const Mesh& mesh, FaceId f) {
  return {mesh.face_vertex(f, 0).idx(), mesh.face_vertex(f, 1).idx(), mesh.face_vertex(f, 2).idx()};
}

TEST(Subdivide, CountsAndTopologyFollowTheOneToFourRule) {
  for (const TriangleSoup& soup : {test::icosphere(1), test::grid(3, 2), test::torus(12, 8)}) {
    const Mesh mesh = make_mesh(soup);
    const TopologySummary before = summarize_topology(mesh);
    const Mesh out = subdivide(mesh);
    ASSERT_MESH_VALID(out);
    const TopologySummary after = summarize_topology(out);
    EXPECT_EQ(after.vertices, before.vertices + before.edges);
    EXPECT_EQ(after.faces, 4 * before.faces);
    EXPECT_EQ(after.edges, 2 * before.edges + 3 * before.faces);
    EXPECT_EQ(after.boundary_loops, before.boundary_loops);
    EXPECT_EQ(after.boundary_edges, 2 * before.boundary_edges);
    EXPECT_EQ(after.components, before.components);
    EXPECT_EQ(after.genus, before.genus);
  }
}

TEST(Subdivide, KeepsOldVerticesAndPutsNewOnesAtTheMidpoints) {
  const Mesh mesh = make_mesh(test::icosphere(1));
  const Mesh out = subdivide(mesh);
  const std::uint32_t nv = std::uint32_t(mesh.num_vertices());
  for (std::uint32_t v = 0; v < nv; ++v) EXPECT_EQ(out.position(VertexId(v)), mesh.position(VertexId(v)));
  // New vertex V + k belongs to the k-th representative halfedge: the exact midpoint of that edge.
  std::uint32_t k = 0;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!mesh.is_edge_representative(h)) continue;
    const Vec3 mid = 0.5 * (mesh.position(mesh.from_vertex(h)) + mesh.position(mesh.to_vertex(h)));
    EXPECT_EQ(out.position(VertexId(nv + k)), mid) << "edge " << hi;
    ++k;
  }
  EXPECT_EQ(nv + k, out.num_vertices());
  // Each face becomes four: three at its corners and the centre one on the midpoints; the surface is the
  // same, so the area is too.
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const auto parent = corners_of(mesh, FaceId(f));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(corners_of(out, FaceId(4 * f + c))[0], parent[c]) << "face " << f;
    for (const std::uint32_t v : corners_of(out, FaceId(4 * f + 3))) EXPECT_GE(v, nv) << "face " << f;
  }
  EXPECT_NEAR(surface_area(out), surface_area(mesh), 1e-12 * surface_area(mesh));
}

TEST(Subdivide, FeatureEdgesPassToBothHalvesAndTheirMidpoint) {
  Mesh mesh = make_mesh(test::grid(2, 2));
  const HalfedgeId marked = mesh.find_edge(VertexId(4), VertexId(5));  // an interior edge
  ASSERT_TRUE(marked.valid());
  mesh.set_edge_flags(marked, kEdgeFeature);
  const Mesh out = subdivide(mesh);
  std::size_t feature_edges = 0;
  for (std::uint32_t hi = 0; hi < out.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!out.is_edge_representative(h) || !(out.halfedge_flags(h) & kEdgeFeature)) continue;
    ++feature_edges;
    // Each half runs from an old end of the marked edge to its midpoint, which is a feature vertex.
    const VertexId a = out.from_vertex(h), b = out.to_vertex(h);
    const VertexId mid = a.idx() >= mesh.num_vertices() ? a : b;
    EXPECT_TRUE(out.vertex_flags(mid) & kVertexFeature);
    EXPECT_EQ(out.position(mid), 0.5 * (mesh.position(VertexId(4)) + mesh.position(VertexId(5))));
  }
  EXPECT_EQ(feature_edges, 2u);
}

TEST(Subdivide, CompactsAMeshWithDeletedElementsFirst) {
  Mesh mesh = make_mesh(test::icosphere(2));
  const HalfedgeId h = mesh.find_edge(VertexId(0), mesh.to_vertex(mesh.halfedge(VertexId(0))));
  ASSERT_TRUE(can_collapse(mesh, h));
  collapse_edge(mesh, h, mesh.position(mesh.to_vertex(h)));
  ASSERT_TRUE(mesh.has_garbage());
  const TopologySummary live = summarize_topology(mesh);
  const Mesh out = subdivide(mesh);
  ASSERT_MESH_VALID(out);
  EXPECT_FALSE(out.has_garbage());
  EXPECT_EQ(out.num_faces(), 4 * live.faces);
  EXPECT_EQ(out.num_vertices(), live.vertices + live.edges);
}

TEST(Subdivide, ToAFaceCountAppliesTheLevelsNeeded) {
  const Mesh mesh = make_mesh(test::icosphere(0));  // 20 faces
  int levels = -1;
  const Mesh out = subdivide_to(mesh, 1000, &levels);
  EXPECT_EQ(levels, 3);  // 20 · 4³ = 1280 is the first count of at least 1000
  EXPECT_EQ(out.num_faces(), 1280u);
  EXPECT_EQ(subdivide_to(mesh, 20, &levels).num_faces(), 20u);
  EXPECT_EQ(levels, 0);
}

TEST(Subdivide, TheSameForAnyThreadCount) {
  const Mesh mesh = make_mesh(test::torus(40, 24));
  const Mesh one = run_with_threads(1, [&] { return subdivide(mesh); });
  const Mesh three = run_with_threads(3, [&] { return subdivide(mesh); });
  ASSERT_EQ(one.num_faces(), three.num_faces());
  EXPECT_TRUE(std::equal(one.positions().begin(), one.positions().end(), three.positions().begin()));
  EXPECT_TRUE(std::equal(one.corner_vertices().begin(), one.corner_vertices().end(), three.corner_vertices().begin()));
}

}  // namespace
}  // namespace evenmesh
