#include "engine/mesh/build.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/mesh/topology.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace evenmesh {
namespace {

using test::make_mesh;

TEST(Build, GridCountsAndBoundary) {
  const Mesh mesh = make_mesh(test::grid(4, 3));
  EXPECT_MESH_VALID(mesh);
  const TopologySummary t = summarize_topology(mesh);
  EXPECT_EQ(t.vertices, 20u);
  EXPECT_EQ(t.faces, 24u);
  EXPECT_EQ(t.edges, 43u);
  EXPECT_EQ(t.boundary_edges, 14u);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(mesh.num_edges(), 43u);
}

TEST(Build, ClosedSurfacesHaveTheirGenus) {
  const TopologySummary sphere = summarize_topology(make_mesh(test::icosphere(2)));
  EXPECT_EQ(sphere.vertices, 162u);
  EXPECT_EQ(sphere.faces, 320u);
  EXPECT_EQ(sphere.edges, 480u);
  EXPECT_EQ(sphere.boundary_loops, 0u);
  EXPECT_EQ(sphere.genus, 0);

  const Mesh torus = make_mesh(test::torus(10, 7));
  EXPECT_MESH_VALID(torus);
  EXPECT_EQ(summarize_topology(torus).genus, 1);

  const TopologySummary tube = summarize_topology(make_mesh(test::tube(12, 4)));
  EXPECT_EQ(tube.boundary_loops, 2u);
  EXPECT_EQ(tube.genus, 0);
}

TEST(Build, TwoComponentsCountSeparately) {
  TriangleSoup soup = test::torus(8, 6);
  const TriangleSoup sphere = test::icosphere(1);
  const auto offset = std::uint32_t(soup.positions.size());
  soup.positions.insert(soup.positions.end(), sphere.positions.begin(), sphere.positions.end());
  for (auto t : sphere.triangles) soup.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const Mesh mesh = make_mesh(soup);
  EXPECT_MESH_VALID(mesh);
  const TopologySummary t = summarize_topology(mesh);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(analyze_soup(soup).components, 2u);
}

TEST(Build, UnreferencedVerticesAreDroppedAndCounted) {
  TriangleSoup soup = test::grid(2, 2);
  soup.positions.insert(soup.positions.begin() + 3, Vec3(7, 7, 7));  // index 3 becomes unused
  for (auto& t : soup.triangles)
    for (auto& v : t)
      if (v >= 3) ++v;
  soup.positions.emplace_back(9, 9, 9);
  const BuildResult r = build_mesh(soup);
  EXPECT_EQ(r.report.soup.unreferenced_vertices.count, 2u);
  EXPECT_EQ(r.report.soup.unreferenced_vertices.first, (std::vector<std::uint32_t>{3, 10}));
  EXPECT_EQ(r.report.dropped_unreferenced_vertices, 2u);
  EXPECT_EQ(r.mesh.num_vertices(), 9u);
  EXPECT_EQ(r.vertex_map[3], kInvalidIndex);
  EXPECT_EQ(r.vertex_map[4], 3u);
  EXPECT_MESH_VALID(r.mesh);
}

TEST(Build, RepeatedIndexAndDuplicateFacesAreDropped) {
  TriangleSoup soup = test::grid(2, 2);
  const std::size_t n = soup.triangles.size();
  soup.triangles.push_back({0, 0, 1});
  const Triangle t = soup.triangles[2];
  soup.triangles.push_back({t[1], t[2], t[0]});  // same face, rotated
  const SoupReport a = analyze_soup(soup);
  EXPECT_EQ(a.repeated_index_faces.count, 1u);
  EXPECT_EQ(a.repeated_index_faces.first[0], n);
  EXPECT_EQ(a.duplicate_faces.count, 1u);
  EXPECT_EQ(a.duplicate_faces.first[0], n + 1);
  EXPECT_TRUE(a.is_oriented_manifold());
  const BuildResult r = build_mesh(soup);
  EXPECT_EQ(r.mesh.num_faces(), n);
  EXPECT_EQ(r.report.dropped_duplicate_faces, 1u);
  EXPECT_MESH_VALID(r.mesh);

  BuildOptions strict;
  strict.drop_duplicate_faces = false;
  EXPECT_THROW(build_mesh(soup, strict), InputError);
}

TEST(Build, InconsistentOrientationIsRepaired) {
  TriangleSoup soup = test::icosphere(1);
  std::swap(soup.triangles[5][0], soup.triangles[5][1]);
  std::swap(soup.triangles[17][1], soup.triangles[17][2]);
  const SoupReport a = analyze_soup(soup);
  EXPECT_EQ(a.inconsistent_edges.count, 6u);
  EXPECT_FALSE(a.is_oriented_manifold());
  const BuildResult r = build_mesh(soup);
  EXPECT_EQ(r.report.reoriented_faces, 2u);
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(summarize_topology(r.mesh).genus, 0);

  BuildOptions strict;
  strict.reorient = false;
  try {
    (void)build_mesh(soup, strict, "sphere.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sphere.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("6 inconsistently oriented edges"), std::string::npos) << e.what();
  }
}

TEST(Build, NonManifoldEdgeIsRefusedWithCountsAndIds) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  soup.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // edge 0-1 carries three faces
  const SoupReport a = analyze_soup(soup);
  EXPECT_EQ(a.non_manifold_edges.count, 1u);
  EXPECT_EQ(a.non_manifold_edges.first[0], 0u);
  try {
    (void)build_mesh(soup, {}, "fan.off");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("fan.off is not a 2-manifold"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1 non-manifold edges (first faces: 0)"), std::string::npos) << msg;
  }
}

TEST(Build, BowtieVertexIsNonManifold) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  soup.triangles = {{0, 1, 2}, {0, 3, 4}};
  const SoupReport a = analyze_soup(soup);
  EXPECT_EQ(a.non_manifold_vertices.count, 1u);
  EXPECT_EQ(a.non_manifold_vertices.first[0], 0u);
  EXPECT_EQ(a.non_manifold_edges.count, 0u);
  EXPECT_EQ(a.boundary_loops, 1u);  // the two triangles' boundaries touch at vertex 0
  EXPECT_EQ(a.components, 1u);
  EXPECT_THROW(build_mesh(soup), InputError);
}

TEST(Build, MoebiusStripIsNotOrientable) {
  TriangleSoup soup;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double u = 2 * 3.141592653589793 * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      soup.positions.emplace_back((1 + w * std::cos(u / 2)) * std::cos(u), (1 + w * std::cos(u / 2)) * std::sin(u),
                                  w * std::sin(u / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a = 2 * i, b = 2 * i + 1;
    std::uint32_t c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    soup.triangles.push_back({a, c, d});
    soup.triangles.push_back({a, d, b});
  }
  try {
    (void)build_mesh(soup, {}, "moebius");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not orientable"), std::string::npos) << e.what();
  }
}

TEST(Build, EmptyOrAllDegenerateSoupIsRefused) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {1, 0, 0}};
  soup.triangles = {{0, 1, 1}};
  EXPECT_THROW(build_mesh(soup), InputError);
  EXPECT_THROW(build_mesh(TriangleSoup{}), InputError);
}

TEST(Build, ZeroAreaFacesAreReportedAndKept) {
  TriangleSoup soup = test::grid(2, 1);
  soup.positions[4] = {2, 0, 0};  // face (0, 1, 4) becomes a segment; the others keep their area
  const SoupReport a = analyze_soup(soup);
  EXPECT_EQ(a.zero_area_faces.count, 1u);
  EXPECT_EQ(build_mesh(soup).mesh.num_faces(), 4u);
}

// The analysis and the build run in parallel chunks; the report (counts and the first ids of each defect)
// and the mesh must not depend on the thread count. A grid large enough for many chunks, with defects
// spread over it.
TEST(Build, ReportAndMeshAreTheSameForAnyThreadCount) {
  TriangleSoup soup = test::grid(120, 90);  // 21,600 faces: several chunks of every parallel loop
  const std::size_t n = soup.triangles.size();
  for (std::size_t f = 1000; f < n; f += 3001) {
    const Triangle t = soup.triangles[f];
    soup.triangles.push_back({t[2], t[0], t[1]});  // a duplicate, rotated
    soup.triangles.push_back({t[0], t[0], t[2]});  // a repeated index
  }
  soup.positions.push_back(Vec3(5, 5, 5));  // unreferenced
  auto key = [](const SoupReport& r) {
    std::vector<std::size_t> k{r.edges, r.boundary_edges, r.boundary_loops, r.components};
    for (const DefectCount* d :
         {&r.unreferenced_vertices, &r.repeated_index_faces, &r.duplicate_faces, &r.zero_area_faces,
          &r.non_manifold_edges, &r.inconsistent_edges, &r.non_manifold_vertices}) {
      k.push_back(d->count);
      k.insert(k.end(), d->first.begin(), d->first.end());
    }
    return k;
  };
  const SoupReport serial = run_with_threads(1, [&] { return analyze_soup(soup); });
  EXPECT_EQ(serial.duplicate_faces.count, 7u);
  EXPECT_EQ(serial.repeated_index_faces.count, 7u);
  EXPECT_EQ(serial.duplicate_faces.first[0], n);
  EXPECT_EQ(serial.repeated_index_faces.first[0], n + 1);
  EXPECT_EQ(serial.unreferenced_vertices.count, 1u);
  EXPECT_TRUE(serial.is_oriented_manifold());
  const BuildResult one = run_with_threads(1, [&] { return build_mesh(soup); });
  EXPECT_MESH_VALID(one.mesh);
  EXPECT_EQ(one.mesh.num_faces(), n);
  for (int threads : {2, 3, 8}) {
    SCOPED_TRACE(threads);
    EXPECT_EQ(key(run_with_threads(threads, [&] { return analyze_soup(soup); })), key(serial));
    const BuildResult many = run_with_threads(threads, [&] { return build_mesh(soup); });
    EXPECT_TRUE(std::ranges::equal(many.mesh.corner_vertices(), one.mesh.corner_vertices()));
    EXPECT_TRUE(std::ranges::equal(many.mesh.opposites(), one.mesh.opposites()));
    EXPECT_TRUE(std::ranges::equal(many.mesh.vertex_halfedges(), one.mesh.vertex_halfedges()));
    EXPECT_TRUE(std::ranges::equal(many.mesh.positions(), one.mesh.positions()));
  }

  // A non-manifold edge and a bowtie vertex far apart in the face order are found the same way.
  TriangleSoup bad = soup;
  const Triangle t = bad.triangles[20000];
  const auto extra = std::uint32_t(bad.positions.size());
  bad.positions.push_back(Vec3(0, 0, 1));
  bad.triangles.push_back({t[0], t[1], extra});  // a third face on edge (t0, t1)
  const SoupReport bad_serial = run_with_threads(1, [&] { return analyze_soup(bad); });
  EXPECT_GE(bad_serial.non_manifold_edges.count, 1u);
  EXPECT_EQ(key(run_with_threads(2, [&] { return analyze_soup(bad); })), key(bad_serial));
}

TEST(Build, SoupTwinsAreTheBuiltMeshsOpposites) {
  for (const TriangleSoup& soup : {test::grid(30, 20), test::icosphere(3)}) {
    const Mesh mesh = make_mesh(soup);
    const std::vector<std::uint32_t> twins = run_with_threads(2, [&] { return soup_twins(soup); });
    EXPECT_TRUE(std::ranges::equal(twins, mesh.opposites()));
  }
}

TEST(Build, SoupRoundTrip) {
  const TriangleSoup soup = test::torus(6, 5);
  const TriangleSoup back = to_soup(make_mesh(soup));
  EXPECT_EQ(back.positions, soup.positions);
  EXPECT_EQ(back.triangles, soup.triangles);
}

}  // namespace
}  // namespace evenmesh
