#include "engine/mesh/reorder.h"

#include "engine/core/parallel.h"
#include "engine/mesh/topology.h"
#include "engine/ops/collapse.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <vector>

namespace evenmesh {
namespace {

using test::make_mesh;

/// A sphere whose vertex ids are shuffled, as a mesh after many operations has them.
Mesh shuffled_sphere(int levels, unsigned seed) {
  TriangleSoup soup = test::icosphere(levels);
  std::vector<std::uint32_t> perm(soup.positions.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(seed));
  TriangleSoup shuffled;
  shuffled.positions.resize(soup.positions.size());
  for (std::size_t v = 0; v < perm.size(); ++v) shuffled.positions[perm[v]] = soup.positions[v];
  for (const Triangle& t : soup.triangles) shuffled.triangles.push_back({perm[t[0]], perm[t[1]], perm[t[2]]});
  return make_mesh(shuffled);
}

/// The mean distance between the ids of an edge's two ends: small when neighbours are close in memory.
double mean_id_gap(const Mesh& mesh) {
  double sum = 0;
  std::size_t n = 0;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (mesh.is_deleted(h) || !mesh.is_edge_representative(h)) continue;
    sum += std::abs(double(mesh.from_vertex(h).idx()) - double(mesh.to_vertex(h).idx()));
    ++n;
  }
  return sum / double(n);
}

/// Every face as its corners' positions, rotated to start at the lexicographically smallest one (so that
/// the corner order, the orientation, is kept but not the ids).
std::multiset<std::array<double, 9>> faces_by_position(const Mesh& mesh) {
  std::multiset<std::array<double, 9>> out;
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    std::array<std::array<double, 3>, 3> p;
    for (int c = 0; c < 3; ++c) {
      const Vec3& q = mesh.position(mesh.face_vertex(FaceId(f), c));
      p[c] = {q.x(), q.y(), q.z()};
    }
    std::rotate(p.begin(), std::min_element(p.begin(), p.end()), p.end());
    std::array<double, 9> key;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) key[3 * c + k] = p[c][k];
    out.insert(key);
  }
  return out;
}

TEST(Reorder, KeepsTheSurfaceAndMapsEveryVertex) {
  const Mesh before = shuffled_sphere(3, 7);
  Mesh mesh = before;
  const std::vector<std::uint32_t> map = reorder_morton(mesh);
  ASSERT_MESH_VALID(mesh);
  ASSERT_EQ(map.size(), before.vertex_capacity());
  std::vector<char> hit(mesh.num_vertices(), 0);
  for (std::uint32_t v = 0; v < map.size(); ++v) {
    ASSERT_LT(map[v], mesh.num_vertices());
    EXPECT_FALSE(hit[map[v]]) << "two vertices map to " << map[v];
    hit[map[v]] = 1;
    EXPECT_EQ(mesh.position(VertexId(map[v])), before.position(VertexId(v)));
  }
  // The same faces, with the same orientation, in other ids; and the same topology.
  EXPECT_EQ(faces_by_position(mesh), faces_by_position(before));
  const TopologySummary t0 = summarize_topology(before), t1 = summarize_topology(mesh);
  EXPECT_EQ(t1.edges, t0.edges);
  EXPECT_EQ(t1.genus, t0.genus);
}

TEST(Reorder, FacesFollowTheirSmallestVertex) {
  Mesh mesh = shuffled_sphere(3, 11);
  reorder_morton(mesh);
  std::uint32_t last = 0;
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const auto c = mesh.face_vertex(FaceId(f), 0).idx(), d = mesh.face_vertex(FaceId(f), 1).idx(),
               e = mesh.face_vertex(FaceId(f), 2).idx();
    const std::uint32_t smallest = std::min({c, d, e});
    EXPECT_GE(smallest, last) << "face " << f;
    last = smallest;
  }
}

TEST(Reorder, BringsNeighboursCloseInMemory) {
  Mesh mesh = shuffled_sphere(4, 3);  // 2,562 vertices
  const double gap_before = mean_id_gap(mesh);
  reorder_morton(mesh);
  const double gap_after = mean_id_gap(mesh);
  // Shuffled ids sit about V/3 apart; along a Z-order curve, neighbours are mostly a few ids apart.
  EXPECT_GT(gap_before, 500);
  EXPECT_LT(gap_after, gap_before / 5) << gap_before << " -> " << gap_after;
}

TEST(Reorder, DropsDeletedElements) {
  Mesh mesh = make_mesh(test::icosphere(2));
  const HalfedgeId h = mesh.find_edge(VertexId(0), mesh.to_vertex(mesh.halfedge(VertexId(0))));
  ASSERT_TRUE(can_collapse(mesh, h));
  const VertexId removed = mesh.from_vertex(h);
  collapse_edge(mesh, h, mesh.position(mesh.to_vertex(h)));
  const std::size_t live_vertices = mesh.num_vertices(), live_faces = mesh.num_faces();
  const std::vector<std::uint32_t> map = reorder_morton(mesh);
  ASSERT_MESH_VALID(mesh);
  EXPECT_FALSE(mesh.has_garbage());
  EXPECT_EQ(mesh.vertex_capacity(), live_vertices);
  EXPECT_EQ(mesh.face_capacity(), live_faces);
  EXPECT_EQ(map[removed.idx()], kInvalidIndex);
}

TEST(Reorder, TheSameForAnyThreadCount) {
  const Mesh input = shuffled_sphere(4, 5);
  Mesh one = input, three = input;
  const auto map1 = run_with_threads(1, [&] { return reorder_morton(one); });
  const auto map3 = run_with_threads(3, [&] { return reorder_morton(three); });
  EXPECT_EQ(map1, map3);
  EXPECT_TRUE(std::equal(one.corner_vertices().begin(), one.corner_vertices().end(), three.corner_vertices().begin()));
}

}  // namespace
}  // namespace evenmesh
