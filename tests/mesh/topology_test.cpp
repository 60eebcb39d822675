#include "engine/mesh/topology.h"

#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

namespace evenmesh {
namespace {

using test::make_mesh;

TEST(Topology, KRingSizesOnTheRegularLattice) {
  // The grid with all diagonals alike is the regular triangular lattice: ring r has 6r vertices.
  const Mesh mesh = make_mesh(test::grid(12, 12));
  const VertexId center(6 * 13 + 6);
  NeighborhoodCollector nc;
  for (int k = 1; k <= 4; ++k) {
    const auto ring = nc.k_ring(mesh, center, k);
    EXPECT_EQ(ring.size(), std::size_t(3 * k * (k + 1))) << "k = " << k;
    for (int r = 1; r <= k; ++r)
      EXPECT_EQ(std::count_if(ring.begin(), ring.end(), [r](const auto& e) { return e.ring == r; }), 6 * r);
    EXPECT_TRUE(std::none_of(ring.begin(), ring.end(), [&](const auto& e) { return e.vertex == center; }));
  }
}

TEST(Topology, KRingDistancesMatchBreadthFirstSearch) {
  const Mesh mesh = make_mesh(test::torus(9, 8));
  NeighborhoodCollector nc;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); v += 7) {
    const auto ring = nc.k_ring(mesh, VertexId(v), 3);
    // Reference: plain BFS over a std::set.
    std::map<std::uint32_t, int> dist{{v, 0}};
    std::vector<std::uint32_t> frontier{v};
    for (int r = 1; r <= 3; ++r) {
      std::vector<std::uint32_t> next;
      for (auto x : frontier)
        mesh.for_each_neighbor(VertexId(x), [&](VertexId u) {
          if (dist.emplace(u.idx(), r).second) next.push_back(u.idx());
        });
      frontier = next;
    }
    ASSERT_EQ(ring.size() + 1, dist.size());
    for (const auto& e : ring) EXPECT_EQ(dist.at(e.vertex.idx()), e.ring);
  }
}

TEST(Topology, EdgeStarGrowsByRings) {
  const Mesh mesh = make_mesh(test::grid(12, 12));
  const HalfedgeId h = mesh.find_halfedge(VertexId(6 * 13 + 6), VertexId(6 * 13 + 7));
  ASSERT_TRUE(h.valid());
  NeighborhoodCollector nc;
  EXPECT_EQ(nc.edge_star(mesh, h, 1).size(), 4u);
  const auto s2 = nc.edge_star(mesh, h, 2);
  EXPECT_EQ(std::count_if(s2.begin(), s2.end(), [](const auto& e) { return e.ring == 0; }), 4);
  EXPECT_EQ(s2.size(), 4u + 10u);  // the lattice neighbours of a rhombus of 4 vertices
  const HalfedgeId boundary = mesh.find_halfedge(VertexId(0), VertexId(1));
  EXPECT_EQ(nc.edge_star(mesh, boundary, 1).size(), 3u);
}

TEST(Topology, BoundaryLoopsFollowTheBoundary) {
  const Mesh mesh = make_mesh(test::grid(5, 3));
  const auto loops = boundary_loops(mesh);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 16u);
  for (std::size_t i = 0; i < loops[0].size(); ++i) {
    const HalfedgeId h = loops[0][i], n = loops[0][(i + 1) % loops[0].size()];
    EXPECT_TRUE(mesh.is_boundary(h));
    EXPECT_EQ(mesh.to_vertex(h), mesh.from_vertex(n));
  }
  EXPECT_EQ(boundary_loops(make_mesh(test::tube(8, 3))).size(), 2u);
}

TEST(Topology, SmallVertexSetMatchesStdSet) {
  SmallVertexSet s;
  std::set<std::uint32_t> ref;
  std::mt19937 rng(7);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 500; ++i) {
      const auto v = std::uint32_t(rng() % 700);
      EXPECT_EQ(s.insert(VertexId(v)), ref.insert(v).second);
    }
    EXPECT_EQ(s.size(), ref.size());
    for (std::uint32_t v = 0; v < 700; ++v) EXPECT_EQ(s.contains(VertexId(v)), ref.count(v) == 1);
    s.clear();
    ref.clear();
    EXPECT_FALSE(s.contains(VertexId(3)));
  }
}

// The marks' generations: each clear empties the set in O(1), whatever was inserted before.
TEST(Topology, MarkedVertexSetMatchesStdSet) {
  MarkedVertexSet s;
  s.reserve(700);
  std::set<std::uint32_t> ref;
  std::mt19937 rng(9);
  for (int round = 0; round < 300; ++round) {
    const int inserts = round % 7 == 0 ? 800 : int(rng() % 40);
    for (int i = 0; i < inserts; ++i) {
      const auto v = std::uint32_t(rng() % 700);
      ASSERT_EQ(s.insert(VertexId(v)), ref.insert(v).second) << "round " << round;
    }
    s.clear();
    ref.clear();
  }
  s.reserve(10);  // never shrinks
  EXPECT_TRUE(s.insert(VertexId(699)));
  EXPECT_FALSE(s.insert(VertexId(699)));
}

TEST(Topology, CompactionIsStableAndKeepsTheMeshValid) {
  Mesh mesh = make_mesh(test::grid(3, 3));
  EXPECT_MESH_VALID(mesh);
  const auto maps = mesh.compact();  // nothing to remove: identity
  for (std::uint32_t v = 0; v < maps.vertex.size(); ++v) EXPECT_EQ(maps.vertex[v], v);
  EXPECT_MESH_VALID(mesh);
}

}  // namespace
}  // namespace evenmesh
