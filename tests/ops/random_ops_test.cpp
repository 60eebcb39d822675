// Thousands of random legal operations on generated meshes, validating the mesh after every one: the
// operations must keep every invariant and the topology (genus, boundary loops) whatever the sequence.

#include "engine/mesh/topology.h"
#include "engine/ops/collapse.h"
#include "engine/ops/flip.h"
#include "engine/ops/split.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace evenmesh {
namespace {

struct Counts {
  int splits = 0, collapses = 0, flips = 0, compactions = 0;
};

void run_random_ops(Mesh& mesh, int steps, unsigned seed, Counts& n) {
  const TopologySummary before = summarize_topology(mesh);
  std::mt19937 rng(seed);
  for (int step = 0; step < steps; ++step) {
    HalfedgeId h;
    do {
      h = HalfedgeId(std::uint32_t(rng() % mesh.halfedge_capacity()));
    } while (mesh.is_deleted(h));
    const Vec3 pa = mesh.position(mesh.from_vertex(h)), pb = mesh.position(mesh.to_vertex(h));
    const double t = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
    const Vec3 p = pa + t * (pb - pa);
    // Keep the size bounded: collapse more often when the mesh has grown.
    const int choice = int(rng() % 3);
    const bool grow = mesh.num_vertices() < 2 * before.vertices;
    if (choice == 0 && grow) {
      split_edge(mesh, h, p);
      ++n.splits;
    } else if (choice == 1 && can_collapse(mesh, h)) {
      collapse_edge(mesh, h, p);
      ++n.collapses;
    } else if (can_flip(mesh, h)) {
      flip_edge(mesh, h);
      ++n.flips;
    } else {
      continue;
    }
    ASSERT_MESH_VALID(mesh) << "after step " << step;
    if (rng() % 200 == 0) {
      mesh.compact();
      ++n.compactions;
      EXPECT_FALSE(mesh.has_garbage());
      ASSERT_MESH_VALID(mesh) << "after compaction at step " << step;
    }
  }
  const TopologySummary after = summarize_topology(mesh);
  EXPECT_EQ(after.genus, before.genus);
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  EXPECT_EQ(after.components, before.components);
}

TEST(RandomOps, Sphere) {
  Mesh mesh = test::make_mesh(test::icosphere(2));
  Counts n;
  run_random_ops(mesh, 4000, 1, n);
  EXPECT_GT(n.splits, 500);
  EXPECT_GT(n.collapses, 500);
  EXPECT_GT(n.flips, 500);
}

TEST(RandomOps, Torus) {
  Mesh mesh = test::make_mesh(test::torus(14, 9));
  Counts n;
  run_random_ops(mesh, 4000, 2, n);
  EXPECT_GT(n.collapses, 100);
}

TEST(RandomOps, GridWithBoundary) {
  Mesh mesh = test::make_mesh(test::grid(12, 10));
  Counts n;
  run_random_ops(mesh, 4000, 3, n);
  EXPECT_GT(n.collapses, 100);
}

TEST(RandomOps, TubeWithTwoBoundaryLoops) {
  Mesh mesh = test::make_mesh(test::tube(16, 6));
  Counts n;
  run_random_ops(mesh, 3000, 4, n);
  EXPECT_GT(n.collapses, 100);
}

}  // namespace
}  // namespace evenmesh
