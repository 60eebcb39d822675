// The dual polygon mesh (engine/apps/dual.h): topology (face sizes, Euler characteristic, boundary policies),
// orientation, vertex placement and thread-count independence.
#include "engine/apps/dual.h"

#include "engine/core/parallel.h"
#include "engine/ops/collapse.h"
#include "engine/mesh/topology.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace evenmesh {
namespace {

/// Directed edges of a polygon soup: (from, to) -> how many faces use it in that direction.
std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed_edges(const PolygonSoup& soup) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    const std::uint32_t b = soup.offsets[f], e = soup.offsets[f + 1];
    for (std::uint32_t k = b; k < e; ++k) ++edges[{soup.indices[k], soup.indices[k + 1 == e ? b : k + 1]}];
  }
  return edges;
}

/// Undirected edges of a polygon soup.
std::set<std::pair<std::uint32_t, std::uint32_t>> undirected_edges(const PolygonSoup& soup) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& [e, n] : directed_edges(soup)) edges.insert(std::minmax(e.first, e.second));
  return edges;
}

/// V - E + F of a polygon soup (vertices: the referenced ones).
long long euler_characteristic(const PolygonSoup& soup) {
  const std::set<std::uint32_t> used(soup.indices.begin(), soup.indices.end());
  return (long long)used.size() - (long long)undirected_edges(soup).size() + (long long)soup.num_faces();
}

/// Newell's normal of dual face f.
Vec3 newell_normal(const PolygonSoup& soup, std::size_t f) {
  Vec3 n = Vec3::Zero();
  const std::uint32_t b = soup.offsets[f], e = soup.offsets[f + 1];
  for (std::uint32_t k = b; k < e; ++k) {
    const Vec3& p = soup.positions[soup.indices[k]];
    const Vec3& q = soup.positions[soup.indices[k + 1 == e ? b : k + 1]];
    n += p.cross(q);
  }
  return n;
}

/// Checks the invariants that hold for the dual of every closed mesh.
void expect_closed_dual(const Mesh& mesh, const DualMesh& dual) {
  const TopologySummary t = summarize_topology(mesh);
  ASSERT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(dual.soup.positions.size(), t.faces);  // a dual vertex per face
  EXPECT_EQ(dual.soup.num_faces(), t.vertices);    // a dual face per vertex
  EXPECT_EQ(dual.stats.faces, t.vertices);
  EXPECT_EQ(dual.stats.bonds, t.edges);  // a bond per edge
  // The polygon mesh is a closed, consistently oriented 2-manifold: every directed edge once, its twin once.
  const auto directed = directed_edges(dual.soup);
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
  EXPECT_EQ(undirected_edges(dual.soup).size(), t.edges);
  EXPECT_EQ(euler_characteristic(dual.soup), t.euler_characteristic);
  // Face sizes are the primal valences, and the histogram says so.
  std::map<int, std::size_t> sizes;
  ASSERT_EQ(dual.primal_vertex.size(), dual.soup.num_faces());
  for (std::size_t f = 0; f < dual.soup.num_faces(); ++f) {
    const int size = int(dual.soup.offsets[f + 1] - dual.soup.offsets[f]);
    EXPECT_EQ(size, mesh.valence(VertexId(dual.primal_vertex[f])));
    ++sizes[size];
  }
  EXPECT_EQ(sizes, dual.stats.faces_by_size);
}

TEST(Dual, IcosphereHasTwelvePentagonsAndOnlyHexagonsOtherwise) {
  for (const int level : {0, 1, 3}) {
    SCOPED_TRACE(level);
    const Mesh mesh = test::make_mesh(test::icosphere(level));
    const DualMesh dual = make_dual(mesh);
    expect_closed_dual(mesh, dual);
    std::map<int, std::size_t> expected{{5, 12}};
    if (level > 0) expected[6] = mesh.num_vertices() - 12;  // the fullerene-like C(20 * 4^level)
    EXPECT_EQ(dual.stats.faces_by_size, expected);
    EXPECT_EQ(euler_characteristic(dual.soup), 2);
  }
}

TEST(Dual, TorusKeepsTheEulerCharacteristic) {
  const Mesh mesh = test::make_mesh(test::torus(24, 12));
  const DualMesh dual = make_dual(mesh, {.placement = DualPlacement::kCircumcenter});
  expect_closed_dual(mesh, dual);
  EXPECT_EQ(euler_characteristic(dual.soup), 0);
}

TEST(Dual, FacesAreOrientedLikeTheSurface) {
  // On a sphere centred at the origin the outward normal at a vertex is its position.
  const Mesh mesh = test::make_mesh(test::icosphere(2));
  for (const DualPlacement placement : {DualPlacement::kCentroid, DualPlacement::kCircumcenter}) {
    const DualMesh dual = make_dual(mesh, {.placement = placement});
    for (std::size_t f = 0; f < dual.soup.num_faces(); ++f)
      EXPECT_GT(newell_normal(dual.soup, f).dot(mesh.position(VertexId(dual.primal_vertex[f]))), 0) << f;
  }
}

TEST(Dual, CentroidsOfAnIcosphereLieOnTheirFaces) {
  const Mesh mesh = test::make_mesh(test::icosphere(1));
  const DualMesh dual = make_dual(mesh);
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const FaceId id(f);
    const Vec3 c = (mesh.position(mesh.face_vertex(id, 0)) + mesh.position(mesh.face_vertex(id, 1)) +
                    mesh.position(mesh.face_vertex(id, 2))) /
                   3.0;
    EXPECT_LT((dual.soup.positions[f] - c).norm(), 1e-15);
  }
}

TEST(Dual, EquilateralPairGivesABondOfEdgeOverSqrt3) {
  // Two equilateral triangles of side a sharing an edge: the bond joins their centroids, a / sqrt(3) apart
  // (docs/method.md §5). All four vertices are on the boundary, so no face is produced (omit).
  const double a = 1.5, h = a * std::sqrt(3.0) / 2;
  TriangleSoup soup;
  soup.positions = {Vec3(0, 0, 0), Vec3(a, 0, 0), Vec3(a / 2, h, 0), Vec3(a / 2, -h, 0)};
  soup.triangles = {{0, 1, 2}, {1, 0, 3}};
  const DualMesh dual = make_dual(test::make_mesh(soup));
  EXPECT_EQ(dual.soup.positions.size(), 2u);
  EXPECT_EQ(dual.soup.num_faces(), 0u);
  EXPECT_EQ(dual.stats.bonds, 1u);
  EXPECT_NEAR(dual.stats.bond_mean, a / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(dual.stats.bond_mean, 0.866025403784, 1e-9);
  EXPECT_EQ(dual.stats.bond_std, 0.0);
  EXPECT_EQ(dual.stats.bond_min, dual.stats.bond_max);
}

TEST(DualVertexPosition, CircumcenterOfARightTriangleIsTheHypotenuseMidpoint) {
  const Vec3 a(1, 2, 3), b(5, 2, 3), c(1, 5, 3);  // right angle at a
  const Vec3 cc = dual_vertex_position(a, b, c, DualPlacement::kCircumcenter);
  EXPECT_LT((cc - 0.5 * (b + c)).norm(), 1e-12);
  EXPECT_LT((dual_vertex_position(a, b, c, DualPlacement::kCentroid) - (a + b + c) / 3.0).norm(), 1e-15);
}

TEST(DualVertexPosition, CircumcenterOfAnEquilateralTriangleIsItsCentroid) {
  const Vec3 a(0, 0, 1), b(1, 0, 0), c(0, 1, 0);
  EXPECT_LT((dual_vertex_position(a, b, c, DualPlacement::kCircumcenter) - Vec3(1, 1, 1) / 3.0).norm(), 1e-12);
}

TEST(DualVertexPosition, CircumcenterIsEquidistantAndCoplanar) {
  const Vec3 a(0.3, -1.2, 0.7), b(2.1, 0.4, -0.5), c(-0.4, 1.9, 1.3);
  const Vec3 cc = dual_vertex_position(a, b, c, DualPlacement::kCircumcenter);
  const double r = (cc - a).norm();
  EXPECT_NEAR((cc - b).norm(), r, 1e-12);
  EXPECT_NEAR((cc - c).norm(), r, 1e-12);
  EXPECT_NEAR((cc - a).dot((b - a).cross(c - a).normalized()), 0, 1e-12);
}

TEST(DualVertexPosition, DegenerateTriangleFallsBackToTheCentroid) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);  // collinear: no circumcircle
  EXPECT_EQ(dual_vertex_position(a, b, c, DualPlacement::kCircumcenter), Vec3(1, 0, 0));
  EXPECT_EQ(dual_vertex_position(a, a, c, DualPlacement::kCircumcenter), (a + a + c) / 3.0);
}

TEST(Dual, GridOmitsBoundaryVertices) {
  // A 4 x 3 grid of squares cut into triangles: 20 vertices of which 6 interior, all of valence 6.
  const Mesh mesh = test::make_mesh(test::grid(4, 3));
  const TopologySummary t = summarize_topology(mesh);
  const DualMesh dual = make_dual(mesh, {.boundary = DualBoundary::kOmit});
  EXPECT_EQ(dual.soup.positions.size(), t.faces);
  EXPECT_EQ(dual.soup.num_faces(), 6u);
  EXPECT_EQ(dual.stats.faces_by_size, (std::map<int, std::size_t>{{6, 6}}));
  EXPECT_EQ(dual.stats.bonds, t.edges - t.boundary_edges);  // one per interior edge
  for (const std::uint32_t v : dual.primal_vertex) EXPECT_FALSE(mesh.is_boundary(VertexId(v)));
  for (const auto& [e, n] : directed_edges(dual.soup)) EXPECT_EQ(n, 1);  // consistently oriented
  // The six hexagons form a disk.
  EXPECT_EQ(euler_characteristic(dual.soup), 1);
}

TEST(Dual, GridClosedWithMidpointsCoversEveryVertex) {
  const Mesh mesh = test::make_mesh(test::grid(4, 3));
  const TopologySummary t = summarize_topology(mesh);
  const DualMesh dual = make_dual(mesh, {.boundary = DualBoundary::kCloseWithMidpoints});
  // Dual vertices: the faces, then the boundary edges' midpoints, then the boundary vertices.
  EXPECT_EQ(dual.soup.positions.size(), t.faces + 2 * t.boundary_edges);
  EXPECT_EQ(dual.soup.num_faces(), t.vertices);
  EXPECT_EQ(dual.stats.bonds, t.edges - t.boundary_edges + 3 * t.boundary_edges);
  // The bonds are exactly the polygon mesh's edges, every directed edge appears once, and the result is a
  // disk like the grid.
  EXPECT_EQ(undirected_edges(dual.soup).size(), dual.stats.bonds);
  for (const auto& [e, n] : directed_edges(dual.soup)) EXPECT_EQ(n, 1);
  EXPECT_EQ(euler_characteristic(dual.soup), t.euler_characteristic);
  // A boundary face is its fan plus the vertex and two midpoints; the vertex itself is a dual vertex.
  for (std::size_t f = 0; f < dual.soup.num_faces(); ++f) {
    const VertexId v(dual.primal_vertex[f]);
    int fan = 0;
    mesh.for_each_face(v, [&](FaceId) { ++fan; });
    const std::uint32_t size = dual.soup.offsets[f + 1] - dual.soup.offsets[f];
    EXPECT_EQ(int(size), mesh.is_boundary(v) ? fan + 3 : fan);
    if (mesh.is_boundary(v)) {
      EXPECT_EQ(dual.soup.positions[dual.soup.indices[dual.soup.offsets[f]]], mesh.position(v));
    }
  }
  // Oriented like the grid (normal +z).
  for (std::size_t f = 0; f < dual.soup.num_faces(); ++f) EXPECT_GT(newell_normal(dual.soup, f).z(), 0) << f;
}

TEST(Dual, TubeBoundaryPoliciesAgreeOnTheInterior) {
  const Mesh mesh = test::make_mesh(test::tube(16, 6));
  const DualMesh omit = make_dual(mesh);
  const DualMesh close = make_dual(mesh, {.boundary = DualBoundary::kCloseWithMidpoints});
  // The face vertices come first in both; the interior faces are the same polygons.
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) EXPECT_EQ(omit.soup.positions[f], close.soup.positions[f]);
  std::map<std::uint32_t, std::vector<std::uint32_t>> interior;
  for (std::size_t f = 0; f < omit.soup.num_faces(); ++f)
    interior[omit.primal_vertex[f]].assign(omit.soup.indices.begin() + omit.soup.offsets[f],
                                           omit.soup.indices.begin() + omit.soup.offsets[f + 1]);
  std::size_t found = 0;
  for (std::size_t f = 0; f < close.soup.num_faces(); ++f) {
    const auto it = interior.find(close.primal_vertex[f]);
    if (it == interior.end()) continue;
    ++found;
    EXPECT_EQ(it->second, std::vector<std::uint32_t>(close.soup.indices.begin() + close.soup.offsets[f],
                                                     close.soup.indices.begin() + close.soup.offsets[f + 1]));
  }
  EXPECT_EQ(found, omit.soup.num_faces());
  EXPECT_EQ(euler_characteristic(close.soup), 0);  // an annulus, like the tube
}

TEST(Dual, SameResultForAnyThreadCount) {
  const Mesh mesh = test::make_mesh(test::torus(300, 120));  // large enough for several parallel chunks
  const DualMesh one =
      run_with_threads(1, [&] { return make_dual(mesh, {.placement = DualPlacement::kCircumcenter}); });
  for (const int threads : {2, 4, 0}) {
    SCOPED_TRACE(threads);
    const DualMesh many =
        run_with_threads(threads, [&] { return make_dual(mesh, {.placement = DualPlacement::kCircumcenter}); });
    EXPECT_EQ(many.soup.positions, one.soup.positions);
    EXPECT_EQ(many.soup.indices, one.soup.indices);
    EXPECT_EQ(many.soup.offsets, one.soup.offsets);
    EXPECT_EQ(many.primal_vertex, one.primal_vertex);
    EXPECT_EQ(many.stats.bond_mean, one.stats.bond_mean);  // bit for bit
    EXPECT_EQ(many.stats.bond_std, one.stats.bond_std);
    EXPECT_EQ(many.stats.bond_min, one.stats.bond_min);
    EXPECT_EQ(many.stats.bond_max, one.stats.bond_max);
  }
}

TEST(Dual, DeletedElementsAreSkippedAndIdsCompacted) {
  // Collapses leave tombstones; the dual of the uncompacted mesh must equal the dual of its compacted copy
  // (dual vertex i = i-th live face, dual face j = j-th live vertex), with primal_vertex naming raw slots.
  Mesh mesh = test::make_mesh(test::icosphere(2));
  int collapsed = 0;
  for (std::uint32_t h = 0; h < mesh.halfedge_capacity() && collapsed < 5; h += 37) {
    const HalfedgeId id(h);
    if (mesh.is_deleted(id) || !can_collapse(mesh, id)) continue;
    collapse_edge(mesh, id, mesh.position(mesh.to_vertex(id)));
    ++collapsed;
  }
  ASSERT_EQ(collapsed, 5);
  ASSERT_TRUE(mesh.has_garbage());
  ASSERT_MESH_VALID(mesh);
  Mesh compacted = mesh;
  const CompactionMaps maps = compacted.compact();
  const DualMesh a = make_dual(mesh), b = make_dual(compacted);
  EXPECT_EQ(a.soup.positions, b.soup.positions);
  EXPECT_EQ(a.soup.indices, b.soup.indices);
  EXPECT_EQ(a.soup.offsets, b.soup.offsets);
  ASSERT_EQ(a.primal_vertex.size(), b.primal_vertex.size());
  for (std::size_t f = 0; f < a.primal_vertex.size(); ++f) {
    EXPECT_FALSE(mesh.is_deleted(VertexId(a.primal_vertex[f])));
    EXPECT_EQ(maps.vertex[a.primal_vertex[f]], b.primal_vertex[f]);
  }
  expect_closed_dual(compacted, b);
  EXPECT_EQ(a.stats.faces_by_size, b.stats.faces_by_size);
}

}  // namespace
}  // namespace evenmesh
