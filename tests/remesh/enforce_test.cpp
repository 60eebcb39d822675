// The interval enforcement (engine/remesh/enforce.h) on small constructed cases.
#include "engine/remesh/enforce.h"

#include "engine/geometry/self_intersection.h"
#include "engine/mesh/build.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <utility>

namespace evenmesh {
namespace {

// A boundary row whose first edge, at a locked corner, is too long while the next one is near the top of
// the interval: the fix must move the row's vertices along the boundary and leave the corner where it is.
// (The boundary respacing used to refuse any chain that held a locked vertex; a bunny run at 0.5 % of its
// diagonal ended with one such edge outside. This small case is fixed by the vertex moves alone, with or
// without the respacing: it checks the enforcement's contract at a corner, not that path.)
TEST(Enforce, RespacesABoundaryRowThatStartsAtALockedCorner) {
  Mesh mesh = test::make_mesh(test::grid(7, 6, 1.0));
  // The y = 0 row: edges 1.55, 1.45, then five of 0.8.
  const double xs[8] = {0.0, 1.55, 3.0, 3.8, 4.6, 5.4, 6.2, 7.0};
  for (int i = 1; i < 7; ++i) mesh.position(VertexId(std::uint32_t(i))).x() = xs[i];
  mesh.set_vertex_flags(VertexId(0u), mesh.vertex_flags(VertexId(0u)) | kVertexLocked);
  const Vec3 corner = mesh.position(VertexId(0u));
  const double emin = 0.7, emax = 1.5;
  ASSERT_EQ(edge_length_stats(mesh, emin, emax).bad(), 1u);
  const ReferenceSurface reference(mesh);
  const EnforceStats s = enforce_interval(mesh, reference, emin, emax, EnforceOptions{});
  if (mesh.has_garbage()) mesh.compact();
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(s.bad_after, 0u);
  EXPECT_EQ(edge_length_stats(mesh, emin, emax).bad(), 0u);
  EXPECT_EQ(mesh.position(VertexId(0u)), corner);
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)  // boundary vertices stay on the square's sides
    if (mesh.is_boundary(VertexId(v))) {
      const Vec3& p = mesh.position(VertexId(v));
      EXPECT_TRUE(std::abs(p.y()) < 1e-12 || std::abs(p.y() - 6) < 1e-12 || std::abs(p.x()) < 1e-12 ||
                  std::abs(p.x() - 7) < 1e-12)
          << p.transpose();
    }
}

// A feature curve between two locked corners, 1.45 long, cut into two edges of 0.725 below emin = 0.9: the
// inner vertex slides, but no position makes both edges long enough, and collapsing it into a corner raises
// the energy of its star (its diagonal neighbour would be 1.76 from the corner). Only a new count of edges
// along the curve fixes it: one edge of 1.45.
TEST(Enforce, GivesACurveBetweenCornersTheCountItsLengthNeeds) {
  Mesh mesh = test::make_mesh(test::grid(6, 6, 1.0));
  const auto at = [](int x, int y) { return VertexId(std::uint32_t(y * 7 + x)); };
  const VertexId a = at(1, 3), m = at(2, 3), b = at(3, 3);
  mesh.position(m).x() = 1.725;
  mesh.position(b).x() = 2.45;
  for (const auto& [u, v] : {std::pair{a, m}, std::pair{m, b}}) {
    const HalfedgeId h = mesh.find_edge(u, v);
    ASSERT_TRUE(h.valid());
    mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) | kEdgeFeature));
  }
  for (const VertexId v : {a, m, b}) mesh.set_vertex_flags(v, std::uint8_t(mesh.vertex_flags(v) | kVertexFeature));
  for (const VertexId v : {a, b}) mesh.set_vertex_flags(v, std::uint8_t(mesh.vertex_flags(v) | kVertexLocked));
  const Vec3 pa = mesh.position(a), pb = mesh.position(b);
  const double emin = 0.9, emax = 1.5;
  ASSERT_GE(edge_length_stats(mesh, emin, emax).bad(), 2u);
  const ReferenceSurface reference(mesh);
  const EnforceStats s = enforce_interval(mesh, reference, emin, emax, EnforceOptions{});
  EXPECT_GE(s.curve_recounts, 1u);
  EXPECT_EQ(s.bad_after, 0u);
  EXPECT_TRUE(mesh.is_deleted(m));
  const HalfedgeId ab = mesh.find_edge(a, b);
  ASSERT_TRUE(ab.valid());
  EXPECT_TRUE(mesh.halfedge_flags(ab) & kEdgeFeature);
  EXPECT_EQ(mesh.position(a), pa);
  EXPECT_EQ(mesh.position(b), pb);
  if (mesh.has_garbage()) mesh.compact();
  ASSERT_MESH_VALID(mesh);
  EXPECT_EQ(edge_length_stats(mesh, emin, emax).bad(), 0u);
}

// A boundary edge too long, between two locked corners, in a triangle that a fold of the same surface
// crosses: any split of the edge makes two faces cross the fold where one did, so the single split is
// refused and so is the recount's split, which is then collapsed back. That collapse took the halfedge
// from the new vertex to the chain's next vertex, which on a boundary exists only when the chain runs with
// the faces' orientation. A chain runs against it when an earlier fix in the same list turned an interior
// edge into a boundary one (a cropped cheese with creases crashed there); this case, where the chain runs
// with it, keeps the collapse-back itself checked in both orientations of the surface.
TEST(Enforce, ARefusedRecountSplitOnABoundaryIsTakenBackInEitherOrientation) {
  for (const bool mirrored : {false, true}) {
    SCOPED_TRACE(mirrored ? "mirrored" : "as built");
    TriangleSoup soup;
    // (B1, B2, c) in z = 0 with its 1.9 base B1-B2; (c, B2, X) rises from its edge B2-c, and (B2, Y, X)
    // comes back down through it, from B2 to (1.8, 0.55, 0).
    soup.positions = {{1.0, 0.0, 0.0}, {2.9, 0.0, 0.0}, {1.8, 0.8, 0.0}, {2.0, 0.8, 0.6}, {1.6, 0.3, -0.6}};
    soup.triangles = {{0, 1, 2}, {2, 1, 3}, {1, 4, 3}};
    if (mirrored)  // the same surface with the other orientation
      for (Triangle& t : soup.triangles) std::swap(t[1], t[2]);
    Mesh mesh = build_mesh(soup).mesh;
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
      mesh.set_vertex_flags(VertexId(v), std::uint8_t(mesh.vertex_flags(VertexId(v)) | kVertexLocked));
    const double emin = 0.5, emax = 1.8;
    ASSERT_EQ(edge_length_stats(mesh, emin, emax).bad(), 1u);
    ASSERT_EQ(find_self_intersections(mesh).count(), 1u);
    const ReferenceSurface reference(mesh);
    const EnforceStats s = enforce_interval(mesh, reference, emin, emax, EnforceOptions{});
    if (mesh.has_garbage()) mesh.compact();
    ASSERT_MESH_VALID(mesh);
    EXPECT_EQ(mesh.num_faces(), 3u) << "every split was taken back";
    EXPECT_EQ(find_self_intersections(mesh).count(), 1u);
    EXPECT_EQ(s.bad_after, 1u);
    EXPECT_GT(s.crossing_refusals, 0u);
  }
}

// The same with an ear: a face (B1, y, B2) below the base, listed first, so that the base is an interior
// edge listed as B2 -> B1 and its ear's edge y-B2, 0.2 long, comes before it in the list. The collapse of
// y into B2 takes the ear away and leaves the base a boundary edge that runs B1 -> B2, against the pair
// the list recorded: the recount's chain then runs against the faces' orientation, and the collapse back
// of its refused split read an invalid halfedge. Only the topological fixes run (a relaxation would move
// y instead). The locked corners must stay where they are: before the collapse trial kept locked vertices,
// the ear's collapse moved B2 off its place (and an ear at B1 removed B1 into y).
TEST(Enforce, ARecountAgainstTheBoundaryOrientationTakesItsSplitBack) {
  TriangleSoup soup;
  soup.positions = {{1.0, 0.0, 0.0}, {2.9, 0.0, 0.0}, {1.8, 0.8, 0.0}, {2.0, 0.8, 0.6}, {1.6, 0.3, -0.6},
                    {2.7, -0.05, 0.0}};
  soup.triangles = {{0, 5, 1}, {0, 1, 2}, {2, 1, 3}, {1, 4, 3}};
  Mesh mesh = build_mesh(soup).mesh;
  for (std::uint32_t v = 0; v < 5; ++v)
    mesh.set_vertex_flags(VertexId(v), std::uint8_t(mesh.vertex_flags(VertexId(v)) | kVertexLocked));
  std::vector<Vec3> locked;
  for (std::uint32_t v = 0; v < 5; ++v) locked.push_back(mesh.position(VertexId(v)));
  const double emin = 0.5, emax = 1.8;
  ASSERT_EQ(edge_length_stats(mesh, emin, emax).bad(), 2u);  // the base and the ear's short edge
  ASSERT_EQ(find_self_intersections(mesh).count(), 1u);
  const ReferenceSurface reference(mesh);
  EnforceOptions options;
  options.relax_sweeps = 0;
  options.region_rings = 0;
  const EnforceStats s = enforce_interval(mesh, reference, emin, emax, options);
  ASSERT_MESH_VALID(mesh);
  for (std::uint32_t v = 0; v < 5; ++v) {
    ASSERT_FALSE(mesh.is_deleted(VertexId(v))) << "locked vertex " << v;
    EXPECT_EQ(mesh.position(VertexId(v)), locked[v]) << "locked vertex " << v;
  }
  EXPECT_TRUE(mesh.is_deleted(VertexId(5u))) << "the ear's vertex is collapsed";
  EXPECT_EQ(mesh.num_faces(), 3u) << "every split was taken back";
  EXPECT_EQ(find_self_intersections(mesh).count(), 1u);
  EXPECT_EQ(s.bad_after, 1u);
  EXPECT_GT(s.crossing_refusals, 0u);
}

// A hexagonal fan of six triangles, its centre 0.05 above its rim (a shallow cone) and its rim locked,
// whose six spokes (0.8) are all shorter than emin = 1: no position on the cone lengthens them all, so the
// free mode lifts the centre, to about 0.7 for the band. With free_max_offset the centre stays within that
// many emin of the input (the cone), and the spokes stay outside: the interval is left to the unbounded
// attempt the remesher runs next.
TEST(Enforce, TheFreeModeKeepsVerticesNearTheSurfaceWhenBounded) {
  TriangleSoup soup;
  const double apex = 0.05;
  soup.positions.emplace_back(0, 0, apex);
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    soup.positions.emplace_back(0.8 * std::cos(a), 0.8 * std::sin(a), 0);
  }
  for (std::uint32_t k = 0; k < 6; ++k) soup.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  const double emin = 1, emax = 1.5;
  for (const double bound : {0.0, 0.1}) {
    Mesh mesh = test::make_mesh(soup);
    for (std::uint32_t v = 1; v <= 6; ++v)
      mesh.set_vertex_flags(VertexId(v), mesh.vertex_flags(VertexId(v)) | kVertexLocked);
    const ReferenceSurface reference(mesh);
    EnforceOptions options;
    options.topology = false;
    options.free_max_offset = bound;
    enforce_interval(mesh, reference, emin, emax, options, /*free=*/true);
    ASSERT_MESH_VALID(mesh);
    const Vec3 centre = mesh.position(VertexId(0u));
    int short_spokes = 0;
    for (std::uint32_t v = 1; v <= 6; ++v) short_spokes += (mesh.position(VertexId(v)) - centre).norm() < emin;
    if (bound == 0) {
      EXPECT_EQ(short_spokes, 0) << "unbounded, the centre rises until the spokes are inside";
      EXPECT_GT(centre.z(), 0.5);
    } else {
      EXPECT_LE((centre - Vec3(0, 0, apex)).norm(), bound * emin * (1 + 1e-9)) << centre.transpose();
      EXPECT_EQ(short_spokes, 6);
    }
  }
}

}  // namespace
}  // namespace evenmesh
