// The fit (engine/remesh/fit.h): vertices move off a coarse input so that the output straddles it. The
// distance must go down, the interval must hold, curve vertices must stay, a flat input must leave the
// mesh where it is, no move may cross another sheet, and the result must not depend on the thread count.
#include "engine/remesh/fit.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/remesh/projection.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/distance.h"
#include "engine/stats/edge_stats.h"
#include "engine/geometry/self_intersection.h"
#include "engine/geometry/triangle.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace evenmesh {
namespace {

/// A remesh of `input` at [emin, emax] with every vertex on the input (the fit off).
Mesh on_surface_remesh(const Mesh& input, double emin, double emax) {
  RemeshOptions o;
  o.emin = emin;
  o.emax = emax;
  o.iterations = 30;
  o.fit.enabled = false;
  return remesh(input, o).mesh;
}

double mean_distance(const Mesh& a, const Mesh& b) {
  DistanceOptions d;
  d.samples_per_direction = 200000;
  return surface_distance(a, b, d).mean();
}

// An icosphere of 80 faces remeshed about 12 times finer: the output's vertices lie on the input's flat
// faces, and its triangles cut under the input's edges and corners. The fit must take a real share of
// that distance away, keep every edge inside and turn no face by more than its limit.
TEST(Fit, BringsAFinerMeshCloserToACoarseInput) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  const double emin = 0.16, emax = 0.24;
  Mesh mesh = on_surface_remesh(input, emin, emax);
  ASSERT_EQ(edge_length_stats(mesh, emin, emax).bad(), 0u);
  const std::vector<Vec3> before(mesh.positions().begin(), mesh.positions().end());
  const double distance_before = mean_distance(mesh, input);

  const ReferenceSurface reference(input);
  const FitOptions options;
  const FitStats s = fit_to_reference(mesh, reference, emin, emax, options);
  ASSERT_MESH_VALID(mesh);
  const double distance_after = mean_distance(mesh, input);
  EXPECT_LT(distance_after, 0.75 * distance_before) << "before " << distance_before << ", after " << distance_after;
  EXPECT_LT(s.sample_distance_last, s.sample_distance_before);
  EXPECT_EQ(s.rounds, options.rounds);
  EXPECT_GT(s.moved_vertices, mesh.num_vertices() / 2);
  EXPECT_EQ(edge_length_stats(mesh, emin, emax).bad(), 0u);

  const double cos_turn = std::cos(options.max_face_turn_deg * 3.14159265358979323846 / 180);
  const std::vector<Vec3> now(mesh.positions().begin(), mesh.positions().end());
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    const FaceId face(f);
    const auto corner = [&](const std::vector<Vec3>& p, int k) { return p[mesh.face_vertex(face, k).idx()]; };
    const Vec3 was = area_vector2(corner(before, 0), corner(before, 1), corner(before, 2));
    const Vec3 is = area_vector2(corner(now, 0), corner(now, 1), corner(now, 2));
    // Each round may turn a face by the limit; the stage's rounds together by at most their sum.
    EXPECT_FALSE(turns_more(was, is, std::cos(options.rounds * std::acos(cos_turn)))) << "face " << f;
  }
}

// On a flat input every sample pair is already at distance zero: nothing may move.
TEST(Fit, LeavesAPlaneWhereItIs) {
  const Mesh input = test::make_mesh(test::grid(4, 4, 0.25));
  const double emin = 0.04, emax = 0.06;
  Mesh mesh = on_surface_remesh(input, emin, emax);
  const ReferenceSurface reference(input);
  const FitStats s = fit_to_reference(mesh, reference, emin, emax, FitOptions{});
  EXPECT_LE(s.max_move, 1e-12);
  for (const Vec3& p : mesh.positions()) EXPECT_LE(std::abs(p.z()), 1e-12);
}

// Boundary vertices and locked vertices stay; so do the ends of an edge outside the interval.
TEST(Fit, KeepsCurveAndLockedVerticesAndBadEdgesInPlace) {
  // A half-sphere: an open coarse input with a boundary loop.
  TriangleSoup soup = test::icosphere(1);
  std::vector<Triangle> upper;
  for (const Triangle& t : soup.triangles) {
    const double z = (soup.positions[t[0]].z() + soup.positions[t[1]].z() + soup.positions[t[2]].z()) / 3;
    if (z > 0) upper.push_back(t);
  }
  soup.triangles = upper;
  const Mesh input = test::make_mesh(soup);
  const double emin = 0.16, emax = 0.24;
  Mesh mesh = on_surface_remesh(input, emin, emax);
  ASSERT_GT(mesh.num_faces(), 100u);
  VertexId locked;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity() && !locked.valid(); ++v)
    if (!mesh.is_boundary(VertexId(v))) locked = VertexId(v);
  ASSERT_TRUE(locked.valid());
  mesh.set_vertex_flags(locked, mesh.vertex_flags(locked) | kVertexLocked);
  // A bad edge: the fit gets an emin just above the shortest interior edge, which is then outside.
  HalfedgeId shortest;
  double shortest_length = 1e300;
  for (std::uint32_t h = 0; h < mesh.halfedge_capacity(); ++h) {
    const HalfedgeId he(h);
    if (mesh.is_boundary(he)) continue;
    const double l = (mesh.position(mesh.to_vertex(he)) - mesh.position(mesh.from_vertex(he))).norm();
    if (l < shortest_length && !mesh.is_boundary(mesh.from_vertex(he)) && !mesh.is_boundary(mesh.to_vertex(he)) &&
        mesh.from_vertex(he) != locked && mesh.to_vertex(he) != locked)
      shortest_length = l, shortest = he;
  }
  ASSERT_TRUE(shortest.valid());
  const double fit_emin = std::nextafter(shortest_length, 1.0);  // exactly that edge is short
  const VertexId a = mesh.from_vertex(shortest), b = mesh.to_vertex(shortest);
  const std::vector<Vec3> before(mesh.positions().begin(), mesh.positions().end());

  const ReferenceSurface reference(input);
  const FitStats s = fit_to_reference(mesh, reference, fit_emin, emax, FitOptions{});
  EXPECT_GT(s.moved_vertices, 0u);
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
    if (mesh.is_boundary(VertexId(v))) {
      EXPECT_EQ(mesh.position(VertexId(v)), before[v]) << "boundary vertex " << v;
    }
  EXPECT_EQ(mesh.position(locked), before[locked.idx()]);
  EXPECT_EQ(mesh.position(a), before[a.idx()]);
  EXPECT_EQ(mesh.position(b), before[b.idx()]);
}

// A flat sheet pulled up toward a reference plane above it, half of it under a quad of another component
// that cannot move (its corners are on its boundary): there the sheet's interior would rise through the
// quad while its rim (boundary vertices do not move) stays below. With
// the guard the stage adds no crossing (and says which moves it dropped); without it, it adds some, which
// is what makes the first half able to fail.
TEST(Fit, DropsTheMovesThatWouldCrossAnotherSheet) {
  const double gap = 0.005;
  TriangleSoup sheet = test::grid(10, 10, 0.1);
  const std::uint32_t first = std::uint32_t(sheet.positions.size());
  // The quad covers the sheet's half x < 0.45: there the fixed rim stays below it and the interior would
  // rise above it; the other half may rise.
  for (const Vec3& p : {Vec3(-1, -1, gap), Vec3(0.45, -1, gap), Vec3(0.45, 2, gap), Vec3(-1, 2, gap)})
    sheet.positions.push_back(p);
  sheet.triangles.push_back({first, first + 1, first + 2});
  sheet.triangles.push_back({first, first + 2, first + 3});
  TriangleSoup plane = test::grid(10, 10, 0.1);
  for (Vec3& p : plane.positions) p.z() = 2 * gap;
  const Mesh input = test::make_mesh(plane);
  const ReferenceSurface reference(input);
  const double emin = 0.05, emax = 0.2;
  const Mesh start = test::make_mesh(sheet);
  ASSERT_EQ(find_self_intersections(start).count(), 0u);

  Mesh unguarded = start;
  FitOptions off;
  off.intersection_guard = false;
  const FitStats s_off = fit_to_reference(unguarded, reference, emin, emax, off);
  EXPECT_GT(find_self_intersections(unguarded).count(), 0u) << "the set-up no longer makes the sheet cross";
  EXPECT_EQ(s_off.crossing_drops, 0u);

  Mesh guarded = start;
  std::vector<FacePair> left;
  const FitStats s = fit_to_reference(guarded, reference, emin, emax, FitOptions{}, {}, &left);
  ASSERT_MESH_VALID(guarded);
  const SelfIntersections after = find_self_intersections(guarded);
  EXPECT_EQ(after.count(), 0u);
  EXPECT_EQ(left, after.pairs);  // what the untangling is handed is the mesh's count
  EXPECT_GT(s.crossing_drops, 0u);
  EXPECT_GT(s.moved_vertices, 10u);  // the rest of the sheet still moved up
  EXPECT_EQ(edge_length_stats(guarded, emin, emax).bad(), edge_length_stats(start, emin, emax).bad());
}

TEST(Fit, GivesTheSameMeshForAnyThreadCount) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  const double emin = 0.08, emax = 0.12;
  const Mesh start = on_surface_remesh(input, emin, emax);
  const ReferenceSurface reference(input);
  std::vector<std::vector<Vec3>> results;
  for (const int threads : {1, 2, 3}) {
    Mesh mesh = start;
    run_with_threads(threads, [&] { return fit_to_reference(mesh, reference, emin, emax, FitOptions{}); });
    results.emplace_back(mesh.positions().begin(), mesh.positions().end());
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}

// Through remesh(): on by default, closer to a coarse input than the on-surface run, with the interval kept.
TEST(Fit, IsPartOfTheDefaultRemesh) {
  const Mesh input = test::make_mesh(test::icosphere(1));
  RemeshOptions o;
  o.emin = 0.16;
  o.emax = 0.24;
  o.iterations = 30;
  ASSERT_TRUE(o.fit.enabled);
  const RemeshResult fitted = remesh(input, o);
  EXPECT_EQ(fitted.stats.o_final, 0u);
  EXPECT_EQ(fitted.stats.fit.rounds, o.fit.rounds);
  o.fit.enabled = false;
  const RemeshResult plain = remesh(input, o);
  EXPECT_EQ(plain.stats.fit.rounds, 0);
  EXPECT_LT(mean_distance(fitted.mesh, input), 0.75 * mean_distance(plain.mesh, input));
}

TEST(Fit, RefusesInvalidOptions) {
  const auto refused = [](auto change) {
    RemeshOptions o;
    o.emin = 1;
    o.emax = 2;
    change(o.fit);
    EXPECT_THROW(check_options(o), InputError);
  };
  refused([](FitOptions& f) { f.rounds = 0; });
  refused([](FitOptions& f) { f.samples_per_face = 0; });
  refused([](FitOptions& f) { f.stiffness = 0; });
  refused([](FitOptions& f) { f.max_move = 2; });
  refused([](FitOptions& f) { f.max_face_turn_deg = 0; });
  refused([](FitOptions& f) { f.cg_iterations = 0; });
}

}  // namespace
}  // namespace evenmesh
