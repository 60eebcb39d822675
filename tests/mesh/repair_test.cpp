#include "engine/mesh/repair.h"

#include "engine/core/error.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/topology.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace evenmesh {
namespace {

/// The repaired soup builds, and its analysis finds no defect.
TopologySummary expect_builds(const RepairResult& r) {
  const SoupReport s = analyze_soup(r.soup);
  EXPECT_TRUE(s.is_oriented_manifold()) << describe_defects(s);
  EXPECT_EQ(s.repeated_index_faces.count, 0u);
  EXPECT_EQ(s.duplicate_faces.count, 0u);
  const Mesh mesh = build_mesh(r.soup).mesh;
  EXPECT_MESH_VALID(mesh);
  EXPECT_EQ(r.vertex_origin.size(), r.soup.positions.size());
  return summarize_topology(mesh);
}

/// A tetrahedron with outward faces on the vertices a, b, c, d (d above the triangle a, b, c taken
/// counter-clockwise).
void add_tetrahedron(TriangleSoup& soup, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  soup.triangles.push_back({a, c, b});
  soup.triangles.push_back({a, b, d});
  soup.triangles.push_back({b, c, d});
  soup.triangles.push_back({c, a, d});
}

TEST(Repair, LeavesAManifoldUnchanged) {
  const TriangleSoup sphere = test::icosphere(2);
  const RepairResult r = repair_soup(sphere);
  EXPECT_FALSE(r.report.changed_faces());
  EXPECT_EQ(r.soup.triangles, sphere.triangles);
  EXPECT_EQ(r.soup.positions, sphere.positions);
}

TEST(Repair, SplitsABowtieVertex) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  soup.triangles = {{0, 1, 2}, {0, 3, 4}};
  ASSERT_EQ(analyze_soup(soup).non_manifold_vertices.count, 1u);
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.split_vertices.count, 1u);
  EXPECT_EQ(r.report.split_vertices.first, std::vector<std::uint32_t>{0});
  EXPECT_EQ(r.report.added_vertices, 1u);
  EXPECT_EQ(r.soup.positions.size(), 6u);
  EXPECT_EQ(repaired_copies(r, 0), (std::vector<std::uint32_t>{0, 1}));
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 2u);
}

TEST(Repair, TwoSolidsTouchingAtAVertexStayClosed) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}, {-1, 0, 0}, {0, -1, 0}, {-0.3, -0.3, -1}};
  add_tetrahedron(soup, 0, 1, 2, 3);
  add_tetrahedron(soup, 0, 5, 4, 6);
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.split_vertices.count, 1u);
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.euler_characteristic, 4);
}

// Two tetrahedra on either side of a shared edge: four faces on it. Each face is glued to its neighbour
// behind it, so each solid closes on its own; pairing a face with the other solid's would not.
TEST(Repair, TwoSolidsSharingAnEdgeStayClosed) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0.5}, {0.5, 1, 0.5}, {-1, 0, 0.5}, {-0.5, -1, 0.5}};
  // Solid A: edge 0-1 with 2 and 3; solid B: edge 0-1 with 4 and 5, on the opposite side.
  soup.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 2, 3}, {1, 3, 2}};
  soup.triangles.push_back({0, 1, 4});
  soup.triangles.push_back({1, 0, 5});
  soup.triangles.push_back({0, 4, 5});
  soup.triangles.push_back({1, 5, 4});
  // Outward orientation of both, so that the test checks the pairing and not the orienting.
  for (Triangle& t : soup.triangles) {
    const Vec3 c = (soup.positions[t[0]] + soup.positions[t[1]] + soup.positions[t[2]]) / 3;
    const bool in_a = std::max({t[0], t[1], t[2]}) <= 3;
    const Vec3 centre = in_a ? Vec3(0.4, 0.3, 0.5) : Vec3(-0.4, -0.3, 0.5);
    const Vec3 n = (soup.positions[t[1]] - soup.positions[t[0]]).cross(soup.positions[t[2]] - soup.positions[t[0]]);
    if (n.dot(c - centre) < 0) std::swap(t[1], t[2]);
  }
  ASSERT_EQ(analyze_soup(soup).non_manifold_edges.count, 1u);
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.cut_edges.count, 1u);
  EXPECT_EQ(r.report.detached_face_sides, 0u);
  EXPECT_EQ(r.report.flipped_faces, 0u);
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.euler_characteristic, 4);
  EXPECT_EQ(repaired_copies(r, 0).size(), 2u);
  EXPECT_EQ(repaired_copies(r, 1).size(), 2u);
}

// A sheet of two faces with a fin on their shared edge: the sheet stays glued, the fin is cut loose.
TEST(Repair, CutsAFinOffASheet) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  soup.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.cut_edges.count, 1u);
  EXPECT_EQ(r.report.detached_face_sides, 1u);
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.edges, 5u + 3u);
  EXPECT_EQ(t.boundary_edges, 4u + 3u);
  // The sheet kept the shared edge: its two faces are joined there.
  const Mesh mesh = build_mesh(r.soup).mesh;
  const auto c0 = repaired_copies(r, 0), c1 = repaired_copies(r, 1);
  std::size_t interior = 0;
  for (std::uint32_t a : c0)
    for (std::uint32_t b : c1) {
      const HalfedgeId h = mesh.find_edge(VertexId(a), VertexId(b));
      if (h.valid() && !mesh.is_boundary(h)) ++interior;
    }
  EXPECT_EQ(interior, 1u);
}

/// A flat hexagonal fan around vertex 0 (ring 1..6, normals +z): one sheet across its two-face spokes.
TriangleSoup hexagon_fan() {
  TriangleSoup soup;
  soup.positions.push_back({0, 0, 0});
  for (int i = 0; i < 6; ++i) {
    const double a = i * std::numbers::pi / 3;
    soup.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (std::uint32_t i = 0; i < 6; ++i) soup.triangles.push_back({0, 1 + i, 1 + (i + 1) % 6});
  return soup;
}

/// Whether the copies of input vertices a and b hold an edge with faces on both sides.
bool interior_edge_between(const RepairResult& r, std::uint32_t a, std::uint32_t b) {
  const Mesh mesh = build_mesh(r.soup).mesh;
  for (std::uint32_t x : repaired_copies(r, a))
    for (std::uint32_t y : repaired_copies(r, b)) {
      const HalfedgeId h = mesh.find_edge(VertexId(x), VertexId(y));
      if (h.valid() && !mesh.is_boundary(h)) return true;
    }
  return false;
}

// A fin on a spoke of a sheet, in front of the sheet's normals or behind them: the sheet stays whole on
// either side (its two faces are one sheet through the other spokes), the fin is the one cut loose. The
// wedge rule alone would glue a fin behind the normals to one side of the sheet and open a slit.
TEST(Repair, KeepsASheetWholeWhicheverSideAFinLiesOn) {
  for (const double side : {1.0, -1.0}) {
    TriangleSoup soup = hexagon_fan();
    soup.positions.push_back({0.5, 0.2, side});
    const bool forward = side < 0;  // the fin runs 0 -> 1 behind the normals, 1 -> 0 in front
    soup.triangles.push_back(forward ? Triangle{0, 1, 7} : Triangle{1, 0, 7});
    ASSERT_EQ(analyze_soup(soup).non_manifold_edges.count, 1u);
    const RepairResult r = repair_soup(soup);
    EXPECT_EQ(r.report.detached_face_sides, 1u) << "side " << side;
    const TopologySummary t = expect_builds(r);
    EXPECT_EQ(t.components, 2u) << "side " << side;
    EXPECT_EQ(t.boundary_loops, 2u) << "side " << side;  // the fan's rim and the fin's
    EXPECT_TRUE(interior_edge_between(r, 0, 1)) << "side " << side;
  }
}

// A flat closed pocket on a sheet: a tent of three faces over an inner face of a grid, so that the face's
// three edges each hold three faces (the face, its grid neighbour and a tent face, the face running opposite
// to both). The grid stays whole across all three, and the tent is cut off as one open component; gluing the
// face to the tent on one edge and to the grid on another would open a slit.
TEST(Repair, CutsAPocketOffASheetWithoutASlit) {
  TriangleSoup soup = test::grid(3, 3);  // face 8 is {5, 6, 10}, the inner square's first half
  ASSERT_EQ(soup.triangles[8], (Triangle{5, 6, 10}));
  const auto apex = std::uint32_t(soup.positions.size());
  soup.positions.push_back({5.0 / 3, 4.0 / 3, 0.05});  // above the face's centroid, close to it
  soup.triangles.push_back({6, 5, apex});
  soup.triangles.push_back({10, 6, apex});
  soup.triangles.push_back({5, 10, apex});
  ASSERT_EQ(analyze_soup(soup).non_manifold_edges.count, 3u);
  const RepairResult r = repair_soup(soup);
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.boundary_loops, 2u);  // the grid's rim and the tent's: no slit
  EXPECT_TRUE(interior_edge_between(r, 5, 6));
  EXPECT_TRUE(interior_edge_between(r, 6, 10));
  EXPECT_TRUE(interior_edge_between(r, 10, 5));
}

TEST(Repair, TooSmallForTheIntervalFollowsTheStripBound) {
  // emax = 1.5: the narrowest strip a zigzag spans is sqrt(1 - 0.75^2) = 0.661 wide.
  const double w = std::sqrt(1 - 0.75 * 0.75);
  // A strip 10 long: area 10 w, boundary about 20 + 2 w.
  EXPECT_TRUE(too_small_for_interval(10 * 0.9 * w, 20 + 1.8 * w, 1.0, 1.5));
  EXPECT_FALSE(too_small_for_interval(10 * 1.1 * w, 20 + 2.2 * w, 1.0, 1.5));
  // From emax = 2 emin on, zigzags join sides of any strip: only the boundary length counts.
  EXPECT_FALSE(too_small_for_interval(0.01, 3.5, 1.0, 2.0));
  EXPECT_TRUE(too_small_for_interval(0.01, 2.9, 1.0, 2.0));
  // Closed: the regular tetrahedron of edge emin, area sqrt(3).
  EXPECT_TRUE(too_small_for_interval(1.7, 0, 1.0, 1.5));
  EXPECT_FALSE(too_small_for_interval(1.8, 0, 1.0, 1.5));
}

TEST(Repair, DropsTheComponentsTooSmallForTheInterval) {
  TriangleSoup soup = test::icosphere(2);  // radius 1, 320 faces
  const auto base = std::uint32_t(soup.positions.size());
  // A sliver 1 long and 0.02 wide, and a closed tetrahedron of edge 0.1, away from the sphere.
  soup.positions.push_back({3, 0, 0});
  soup.positions.push_back({4, 0, 0});
  soup.positions.push_back({3.5, 0.02, 0});
  soup.triangles.push_back({base, base + 1, base + 2});
  const std::uint32_t t = base + 3;
  soup.positions.push_back({3, 2, 0});
  soup.positions.push_back({3.1, 2, 0});
  soup.positions.push_back({3.05, 2.087, 0});
  soup.positions.push_back({3.05, 2.029, 0.082});
  add_tetrahedron(soup, t, t + 1, t + 2, t + 3);
  RepairOptions options;
  options.interval_emin = 0.12;  // the tetrahedron's area, 0.017, is below sqrt(3)·0.12² = 0.025
  options.interval_emax = 0.18;
  const RepairResult r = repair_soup(soup, options);
  EXPECT_EQ(r.report.narrow_components.count, 2u);
  EXPECT_EQ(r.report.narrow_components.first, (std::vector<std::uint32_t>{320, 321}));
  EXPECT_EQ(r.report.narrow_component_faces, 5u);
  EXPECT_EQ(r.soup.triangles.size(), 320u);
  EXPECT_EQ(expect_builds(r).components, 1u);
  // Without the interval both stay, and the built mesh's count names the two the interval would drop.
  const RepairResult kept = repair_soup(soup);
  EXPECT_EQ(kept.soup.triangles.size(), 325u);
  EXPECT_EQ(count_components_too_small(build_mesh(kept.soup).mesh, 0.12, 0.18), 2u);
  EXPECT_EQ(count_components_too_small(build_mesh(r.soup).mesh, 0.12, 0.18), 0u);
  // With a coarser interval the sphere goes too, and nothing is left.
  options.interval_emin = 3;  // the sphere's area, 12.5, is below sqrt(3)·3² = 15.6
  options.interval_emax = 4.5;
  EXPECT_THROW(repair_soup(soup, options), InputError);
}

TEST(Repair, CutsAMoebiusBandOnceToOrientIt) {
  TriangleSoup soup;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * 3.14159265358979 * i / n;
    const double w = 0.3 * std::cos(t / 2), h = 0.3 * std::sin(t / 2);
    const Vec3 centre(std::cos(t), std::sin(t), 0), radial(std::cos(t), std::sin(t), 0);
    soup.positions.push_back(centre + w * radial + Vec3(0, 0, h));
    soup.positions.push_back(centre - w * radial - Vec3(0, 0, h));
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = 2 * i, b = 2 * i + 1;
    // The last strip joins the band's ends with a half twist: top meets bottom.
    const std::uint32_t c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    soup.triangles.push_back({a, b, c});
    soup.triangles.push_back({b, d, c});
  }
  EXPECT_THROW(build_mesh(soup), InputError);
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.orientation_cuts.count, 1u);
  const TopologySummary t = expect_builds(r);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundary_loops, 1u);
}

TEST(Repair, OrientsAFlippedFace) {
  TriangleSoup soup = test::icosphere(1);
  std::swap(soup.triangles[7][1], soup.triangles[7][2]);
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.flipped_faces, 1u);
  EXPECT_EQ(expect_builds(r).boundary_edges, 0u);
}

TEST(Repair, WeldsASeamOfIdenticalPositions) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  soup.triangles = {{0, 1, 2}, {3, 5, 4}};
  const RepairResult welded = repair_soup(soup);
  EXPECT_EQ(welded.report.welded_vertices, 2u);
  EXPECT_EQ(welded.weld_target, (std::vector<std::uint32_t>{0, 1, 2, 1, 2, 5}));
  const TopologySummary t = expect_builds(welded);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.vertices, 4u);

  RepairOptions no_weld;
  no_weld.weld_tolerance = -1;
  const RepairResult apart = repair_soup(soup, no_weld);
  EXPECT_EQ(apart.report.welded_vertices, 0u);
  EXPECT_EQ(expect_builds(apart).components, 2u);
}

TEST(Repair, WeldsWithinTheToleranceOnly) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1 + 1e-7, 0, 0}, {0, 1 - 1e-7, 0}, {1, 1, 0}};
  soup.triangles = {{0, 1, 2}, {3, 5, 4}};
  EXPECT_EQ(repair_soup(soup).report.welded_vertices, 0u);
  RepairOptions options;
  options.weld_tolerance = 1e-6;  // of the diagonal, about 1.4e-6 here
  const RepairResult r = repair_soup(soup, options);
  EXPECT_EQ(r.report.welded_vertices, 2u);
  EXPECT_EQ(expect_builds(r).components, 1u);
  options.weld_tolerance = 1e-8;
  EXPECT_EQ(repair_soup(soup, options).report.welded_vertices, 0u);
}

TEST(Repair, WeldingAShortEdgeDropsItsFaces) {
  // A needle: vertex 3 lies 1e-9 from vertex 1. Welding them drops the face that joins them.
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1e-9, 0}, {1, 1, 0}};
  soup.triangles = {{0, 1, 2}, {1, 3, 2}, {3, 4, 2}};
  RepairOptions options;
  options.weld_tolerance = 1e-6;
  const RepairResult r = repair_soup(soup, options);
  EXPECT_EQ(r.report.repeated_index_faces.first, std::vector<std::uint32_t>{1});
  EXPECT_EQ(r.soup.triangles.size(), 2u);
  EXPECT_EQ(expect_builds(r).components, 1u);
}

TEST(Repair, DropsDuplicatesAndRepeatedIndices) {
  TriangleSoup soup = test::icosphere(1);
  soup.triangles.push_back(soup.triangles[3]);
  soup.triangles.push_back({soup.triangles[5][0], soup.triangles[5][2], soup.triangles[5][1]});
  soup.triangles.push_back({4, 4, 7});
  const auto n = std::uint32_t(soup.triangles.size());
  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.duplicate_faces.first, (std::vector<std::uint32_t>{n - 3, n - 2}));
  EXPECT_EQ(r.report.repeated_index_faces.first, std::vector<std::uint32_t>{n - 1});
  EXPECT_EQ(expect_builds(r).boundary_edges, 0u);
}

TEST(Repair, DropsComponentsBelowTheMinimum) {
  TriangleSoup soup = test::icosphere(1);  // 80 faces
  const auto base = std::uint32_t(soup.positions.size());
  soup.positions.push_back({5, 0, 0});
  soup.positions.push_back({6, 0, 0});
  soup.positions.push_back({5, 1, 0});
  soup.triangles.push_back({base, base + 1, base + 2});
  RepairOptions options;
  options.min_component_faces = 2;
  const RepairResult r = repair_soup(soup, options);
  EXPECT_EQ(r.report.dropped_components, 1u);
  EXPECT_EQ(r.report.dropped_component_faces, 1u);
  EXPECT_EQ(r.soup.triangles.size(), 80u);
  EXPECT_EQ(r.soup.positions.size(), base);
  EXPECT_EQ(expect_builds(r).components, 1u);
  options.min_component_faces = 1000;
  EXPECT_THROW(repair_soup(soup, options), InputError);
}

TEST(Repair, MapsFeatureEdgesOntoEveryCopy) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  soup.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const RepairResult r = repair_soup(soup);
  const std::array<std::uint32_t, 2> edges[] = {{0, 1}, {2, 4}};
  const auto mapped = map_edges_through_repair(r, edges);
  // Edge 0-1 exists twice after the cut (the sheet's and the fin's); 2-4 is no edge and maps to its ends.
  ASSERT_EQ(mapped.size(), 3u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(r.vertex_origin[mapped[k][0]], 0u);
    EXPECT_EQ(r.vertex_origin[mapped[k][1]], 1u);
  }
  EXPECT_NE(mapped[0], mapped[1]);
  EXPECT_EQ(r.vertex_origin[mapped[2][0]], 2u);
  EXPECT_EQ(r.vertex_origin[mapped[2][1]], 4u);
}

TEST(Repair, TheBundledBeetleBuilds) {
  const ReadResult read = read_mesh(test::data_dir() / "beetle.obj");
  const SoupReport before = analyze_soup(read.soup);
  ASSERT_GT(before.non_manifold_edges.count, 0u);
  ASSERT_GT(before.non_manifold_vertices.count, 0u);
  const RepairResult r = repair_soup(read.soup);
  EXPECT_EQ(r.report.cut_edges.count, before.non_manifold_edges.count);
  expect_builds(r);
  // The check on the built mesh and the repair with the interval agree on what is too small (1 % of the
  // diagonal, as remesh --repair --relative-to bbox-diagonal --emin 0.008 --emax 0.012 resolves it).
  const BuildResult built = build_mesh(r.soup);
  const double emin = 0.008 * built.report.soup.bbox_diagonal, emax = 0.012 * built.report.soup.bbox_diagonal;
  RepairOptions options;
  options.interval_emin = emin;
  options.interval_emax = emax;
  const std::size_t dropped = repair_soup(read.soup, options).report.narrow_components.count;
  EXPECT_GT(dropped, 0u);
  EXPECT_EQ(count_components_too_small(built.mesh, emin, emax), dropped);
}

// Acceptance: a mesh whose only defect is a non-manifold vertex (two spheres touching at one) remeshes after
// the repair into two closed spheres with every edge inside the interval.
TEST(Repair, TwoSpheresTouchingAtAVertexRemeshInsideTheInterval) {
  const TriangleSoup sphere = test::icosphere(3);
  TriangleSoup soup = sphere;
  // The second sphere: the first reflected through its vertex 0 (which it shares), faces reversed since a
  // point reflection turns orientation around.
  const Vec3 p0 = sphere.positions[0];
  const auto n = std::uint32_t(sphere.positions.size());
  for (std::uint32_t v = 1; v < n; ++v) soup.positions.push_back(2 * p0 - sphere.positions[v]);
  auto image = [&](std::uint32_t v) { return v == 0 ? 0u : n + v - 1; };
  for (const Triangle& t : sphere.triangles) soup.triangles.push_back({image(t[0]), image(t[2]), image(t[1])});
  const SoupReport before = analyze_soup(soup);
  ASSERT_EQ(before.non_manifold_vertices.count, 1u);
  ASSERT_EQ(before.non_manifold_edges.count, 0u);
  EXPECT_THROW(build_mesh(soup), TopologyError);

  const RepairResult r = repair_soup(soup);
  EXPECT_EQ(r.report.split_vertices.first, std::vector<std::uint32_t>{0});
  const Mesh input = build_mesh(r.soup).mesh;
  RemeshOptions options;
  options.emin = 0.08;  // the spheres' radius is 1
  options.emax = 0.12;
  options.iterations = 20;
  const RemeshResult out = remesh(input, options);
  EXPECT_MESH_VALID(out.mesh);
  EXPECT_TRUE(out_of_interval_edges(out.mesh, options.emin, options.emax).empty());
  const TopologySummary t = summarize_topology(out.mesh);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.genus, 0);
}

// Random soups over few vertices hold every kind of defect at once: whatever repair_soup() returns builds.
TEST(Repair, RandomSoupsAlwaysBuildAfterRepair) {
  std::mt19937 rng(12345);
  int built = 0;
  for (int trial = 0; trial < 300; ++trial) {
    TriangleSoup soup;
    const int nv = 4 + int(rng() % 12), nf = 1 + int(rng() % 120);
    std::uniform_real_distribution<double> coord(-1, 1);
    for (int v = 0; v < nv; ++v) {
      // Some vertices on a coarse lattice, so that identical positions and collinear corners occur.
      if (rng() % 3 == 0)
        soup.positions.push_back(Vec3(double(rng() % 3), double(rng() % 3), 0));
      else
        soup.positions.push_back(Vec3(coord(rng), coord(rng), coord(rng)));
    }
    for (int f = 0; f < nf; ++f)
      soup.triangles.push_back({std::uint32_t(rng() % nv), std::uint32_t(rng() % nv), std::uint32_t(rng() % nv)});
    RepairOptions options;
    options.weld_tolerance = trial % 3 == 0 ? -1 : trial % 3 == 1 ? 0 : 0.05;
    try {
      const RepairResult r = repair_soup(soup, options);
      expect_builds(r);
      ++built;
    } catch (const InputError& e) {
      // Only a soup with nothing usable may be refused.
      EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(built, 250);
}

}  // namespace
}  // namespace evenmesh
