// Sharp features: detection by dihedral angle (engine/remesh/features.h), and a remesh that keeps them.
#include "engine/remesh/features.h"

#include "engine/core/error.h"
#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/ops/split.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"
#include "tests/remesh/camelhead.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace evenmesh {
namespace {

FeatureOptions detect(double min_curve_length = 0, double min_corner_spacing = 0) {
  FeatureOptions f;
  f.detect = true;
  f.angle = 60;
  f.min_curve_length = min_curve_length;
  f.min_corner_spacing = min_corner_spacing;
  return f;
}

std::size_t count_feature_vertices(const Mesh& mesh) {
  std::size_t n = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
    if (!mesh.is_deleted(VertexId(v)) && (mesh.vertex_flags(VertexId(v)) & kVertexFeature)) ++n;
  return n;
}

TEST(Features, CubeHasTwelveCreasesAndEightCorners) {
  for (const double cell : {1.0, 0.25}) {
    Mesh mesh = test::make_mesh(test::box(1, 1, 1, cell));
    const FeatureMarks marks = mark_features(mesh, detect());
    const std::size_t per_edge = std::size_t(std::lround(1 / cell));
    EXPECT_EQ(marks.edges, 12 * per_edge) << "cell " << cell;
    EXPECT_EQ(marks.detected_edges, marks.edges);
    EXPECT_EQ(marks.corners.size(), 8u);
    EXPECT_EQ(marks.curve_vertices, 12 * (per_edge - 1));
    EXPECT_EQ(count_feature_vertices(mesh), 8 + marks.curve_vertices);
    for (VertexId c : marks.corners) {  // the corners are the cube's, and they are not locked by marking
      const Vec3& p = mesh.position(c);
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(p[k] == 0 || p[k] == 1) << p.transpose();
      EXPECT_FALSE(mesh.vertex_flags(c) & kVertexLocked);
    }
  }
}

TEST(Features, CylinderRimsAreTwoCreaseLoopsWithoutCorners) {
  Mesh mesh = test::make_mesh(test::fan_capped_cylinder(48, 1.0, 2.0));
  const FeatureMarks marks = mark_features(mesh, detect());
  EXPECT_EQ(marks.edges, 96u);  // the side turns by 7.5° between quads, the caps' fans are flat
  EXPECT_EQ(marks.corners.size(), 0u);
  EXPECT_EQ(marks.curve_vertices, 96u);
}

TEST(Features, NothingIsDetectedWhenDetectionIsOff) {
  Mesh mesh = test::make_mesh(test::box(1, 1, 1, 0.5));
  FeatureOptions off = detect();
  off.detect = false;
  const FeatureMarks marks = mark_features(mesh, off);
  EXPECT_EQ(marks.edges, 0u);
  EXPECT_EQ(count_feature_vertices(mesh), 0u);
  // An edge the caller marked is kept either way, and its ends (one feature edge each) are corners.
  const HalfedgeId h = mesh.find_halfedge(VertexId(0u), mesh.to_vertex(mesh.halfedge(VertexId(0u))));
  mesh.set_edge_flags(h, kEdgeFeature);
  const FeatureMarks user = mark_features(mesh, off);
  EXPECT_EQ(user.edges, 1u);
  EXPECT_EQ(user.corners.size(), 2u);
}

// A scan's noise: one vertex of a fine sphere pulled out into a spike makes a few sharp edges around it.
// As a piece shorter than min_curve_length they are not features.
TEST(Features, ShortPiecesAreDroppedAndCloseCornersMerged) {
  TriangleSoup soup = test::icosphere(3, 1.0);
  soup.positions[0] *= 1.5;
  Mesh spiky = test::make_mesh(soup);
  const FeatureMarks kept = mark_features(spiky, detect(0.0));
  EXPECT_GT(kept.edges, 0u);
  Mesh filtered = test::make_mesh(soup);
  const FeatureMarks dropped = mark_features(filtered, detect(10.0));
  EXPECT_EQ(dropped.edges, 0u);
  EXPECT_EQ(dropped.dropped_edges, kept.edges);
  EXPECT_EQ(count_feature_vertices(filtered), 0u);

  // A piece with more junctions and sharp turns than its length holds at the corner spacing is noise too:
  // the spike's star of sharp edges meets at its tip.
  double length = 0;
  for (std::uint32_t hi = 0; hi < spiky.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (spiky.is_edge_representative(h) && (spiky.halfedge_flags(h) & kEdgeFeature))
      length += (spiky.position(spiky.to_vertex(h)) - spiky.position(spiky.from_vertex(h))).norm();
  }
  Mesh crowded = test::make_mesh(soup);
  const FeatureMarks zigzag = mark_features(crowded, detect(0.0, length));
  EXPECT_EQ(zigzag.edges, 0u);
  EXPECT_EQ(zigzag.dropped_edges, kept.edges);
  Mesh sparse = test::make_mesh(soup);
  EXPECT_EQ(mark_features(sparse, detect(0.0, 0.01 * length)).edges, kept.edges);

  // A plate 0.01 thick: its corners come in pairs 0.01 apart; with a spacing of 0.05 one of each pair stays.
  Mesh plate = test::make_mesh(test::box(1, 1, 0.01, 0.5));
  const FeatureMarks marks = mark_features(plate, detect(0.0, 0.05));
  EXPECT_EQ(marks.corners.size(), 4u);
  EXPECT_EQ(marks.merged_corners, 4u);
}

// A sharp turn of one crease next to a junction of three (the cheese has one 0.16·emin from it): of the two,
// the junction stays the corner, though it comes later in vertex order, and the turn is left to slide.
TEST(Features, AJunctionOutranksASharpTurnNearIt) {
  Mesh mesh = test::make_mesh(test::grid(12, 12));
  const auto at = [](int x, int y) { return VertexId(std::uint32_t(y * 13 + x)); };
  const auto mark_path = [&](std::initializer_list<std::pair<int, int>> path) {
    const std::pair<int, int>* prev = nullptr;
    for (const auto& p : path) {
      if (prev) {
        const HalfedgeId h = mesh.find_edge(at(prev->first, prev->second), at(p.first, p.second));
        ASSERT_TRUE(h.valid());
        mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) | kEdgeFeature));
      }
      prev = &p;
    }
  };
  mark_path({{2, 5}, {3, 5}, {4, 5}, {5, 5}, {5, 4}, {5, 3}, {5, 2}});  // turns by 90 degrees at (5, 5)
  mark_path({{6, 6}, {7, 6}, {8, 6}, {9, 6}});                          // three branches from (6, 6)
  mark_path({{6, 6}, {6, 7}, {6, 8}, {6, 9}});
  mark_path({{6, 6}, {5, 6}, {4, 6}});
  FeatureOptions options = detect(0.0, 1.5);  // (5, 5) and (6, 6) are 1.41 apart
  const FeatureMarks marks = mark_features(mesh, options);
  const auto is_corner = [&](VertexId v) { return std::binary_search(marks.corners.begin(), marks.corners.end(), v); };
  ASSERT_LT(at(5, 5).idx(), at(6, 6).idx());
  EXPECT_TRUE(is_corner(at(6, 6)));
  EXPECT_FALSE(is_corner(at(5, 5)));
  EXPECT_EQ(marks.merged_corners, 1u);
  EXPECT_EQ(marks.corners.size(), 6u);  // the junction and the five curve ends
  EXPECT_TRUE(std::is_sorted(marks.corners.begin(), marks.corners.end()));
}

TEST(Features, SplittingAFeatureEdgeKeepsTheCurve) {
  Mesh mesh = test::make_mesh(test::box(1, 1, 1, 1));
  mark_features(mesh, detect());
  HalfedgeId crease, plain;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (mesh.halfedge_flags(h) & kEdgeFeature)
      crease = h;
    else
      plain = h;
  }
  ASSERT_TRUE(crease.valid() && plain.valid());
  const VertexId a = mesh.from_vertex(crease), b = mesh.to_vertex(crease);
  const VertexId m = split_edge(mesh, crease, 0.5 * (mesh.position(a) + mesh.position(b)));
  ASSERT_MESH_VALID(mesh);
  EXPECT_TRUE(mesh.vertex_flags(m) & kVertexFeature);
  EXPECT_TRUE(mesh.halfedge_flags(mesh.find_halfedge(a, m)) & kEdgeFeature);
  EXPECT_TRUE(mesh.halfedge_flags(mesh.find_halfedge(m, b)) & kEdgeFeature);
  EXPECT_TRUE(mesh.halfedge_flags(mesh.find_halfedge(m, a)) & kEdgeFeature);  // both halfedges
  const VertexId c = mesh.opposite_vertex(mesh.find_halfedge(a, m));
  EXPECT_FALSE(mesh.halfedge_flags(mesh.find_halfedge(m, c)) & kEdgeFeature);
  const VertexId n =
      split_edge(mesh, plain, 0.5 * (mesh.position(mesh.from_vertex(plain)) + mesh.position(mesh.to_vertex(plain))));
  EXPECT_FALSE(mesh.vertex_flags(n) & kVertexFeature);
}

/// Whether p lies on the surface of the unit cube (within tol).
bool on_unit_cube(const Vec3& p, double tol) {
  const bool inside = (p.array() >= -tol).all() && (p.array() <= 1 + tol).all();
  const bool on_face = (p.array().abs() <= tol).any() || ((p.array() - 1).abs() <= tol).any();
  return inside && on_face;
}

// Detection is on by default, at 60°; marked edges are kept either way.
TEST(Features, DetectionIsOnByDefault) {
  RemeshOptions defaults;
  EXPECT_TRUE(defaults.features.detect);
  EXPECT_EQ(defaults.features.angle, 60.0);
  Mesh mesh = test::make_mesh(test::box(1, 1, 1, 1));
  const FeatureMarks marks = mark_features(mesh, defaults.features);
  EXPECT_EQ(marks.edges, 12u);
  EXPECT_EQ(marks.corners.size(), 8u);
  defaults.features.detect = false;
  Mesh off = test::make_mesh(test::box(1, 1, 1, 1));
  EXPECT_EQ(mark_features(off, defaults.features).edges, 0u);
}

/// The unit box in cells of 0.1, with every vertex off its 12 edges moved along its side's normal by
/// +amplitude or -amplitude in a checkerboard: the sides fold at every edge by about twice the tilt
/// atan(2·amplitude / 0.1), the box's edges stay 90° creases give or take the tilt of the faces next to them.
Mesh roughened_box(double amplitude) {
  TriangleSoup soup = test::box(1, 1, 1, 0.1);
  for (Vec3& p : soup.positions) {
    int side = -1, sides = 0;
    long long parity = 0;
    for (int k = 0; k < 3; ++k) {
      parity += std::llround(10 * p[k]);
      if (p[k] == 0 || p[k] == 1) {
        ++sides;
        side = k;
      }
    }
    if (sides == 1) p[side] += parity % 2 ? amplitude : -amplitude;  // not on an edge of the box
  }
  return test::make_mesh(soup);
}

/// Feature edges of `mesh` along the edges of the unit box (both ends on two of its sides).
std::size_t box_edge_features(const Mesh& mesh) {
  const auto on_edge = [](const Vec3& p) {
    int sides = 0;
    for (int k = 0; k < 3; ++k) sides += p[k] == 0 || p[k] == 1;
    return sides >= 2;
  };
  std::size_t n = 0;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (mesh.is_deleted(h) || !mesh.is_edge_representative(h) || !(mesh.halfedge_flags(h) & kEdgeFeature)) continue;
    n += on_edge(mesh.position(mesh.from_vertex(h))) && on_edge(mesh.position(mesh.to_vertex(h)));
  }
  return n;
}

// A crease between rough flanks is a scan's fold of noise, not a machined crease (FeatureOptions::
// max_flank_angle): the box's edges are kept while its sides are smooth or nearly so, and dropped, as rough
// pieces, once its sides are rough; with the rule off they are kept again.
TEST(Features, CreasesWithRoughFlanksAreDropped) {
  FeatureOptions o = detect();
  Mesh smooth = roughened_box(0.0);
  const FeatureMarks flat = mark_features(smooth, o);
  EXPECT_EQ(box_edge_features(smooth), 120u);
  EXPECT_EQ(flat.rough_edges, 0u);
  Mesh mild = roughened_box(0.002);
  mark_features(mild, o);
  EXPECT_EQ(box_edge_features(mild), 120u);
  Mesh rough = roughened_box(0.02);
  const FeatureMarks noisy = mark_features(rough, o);
  EXPECT_EQ(box_edge_features(rough), 0u);
  EXPECT_GE(noisy.rough_edges, 120u);
  o.max_flank_angle = 180;
  Mesh kept = roughened_box(0.02);
  const FeatureMarks all = mark_features(kept, o);
  EXPECT_EQ(all.rough_edges, 0u);
  EXPECT_EQ(box_edge_features(kept), 120u);
}

// The 12-triangle cube at edge 1/20 of its side: the output is the cube (every vertex on it, the same
// area), its 8 corners are where they were, its creases are covered by feature edges, and every edge is
// inside the interval.
TEST(Features, TwelveTriangleCubeComesOutACube) {
  const Mesh input = test::make_mesh(test::box(1, 1, 1, 1));
  RemeshOptions o;
  o.emin = 0.04;
  o.emax = 0.06;
  o.features = detect(-1, -1);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u) << "o_enforce " << r.stats.o_enforce;
  EXPECT_NEAR(surface_area(r.mesh), 6.0, 1e-9);
  std::set<std::array<double, 3>> corners;
  double crease_length = 0;
  for (std::uint32_t v = 0; v < r.mesh.vertex_capacity(); ++v) {
    const Vec3& p = r.mesh.position(VertexId(v));
    EXPECT_TRUE(on_unit_cube(p, 1e-12)) << p.transpose();
    if (std::all_of(p.data(), p.data() + 3, [](double x) { return x == 0 || x == 1; }))
      corners.insert({p.x(), p.y(), p.z()});
  }
  EXPECT_EQ(corners.size(), 8u);
  for (std::uint32_t hi = 0; hi < r.mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!r.mesh.is_edge_representative(h) || !(r.mesh.halfedge_flags(h) & kEdgeFeature)) continue;
    const Vec3 a = r.mesh.position(r.mesh.from_vertex(h)), b = r.mesh.position(r.mesh.to_vertex(h));
    // A feature edge runs along a cube edge: two coordinates are 0 or 1 at both ends.
    int fixed = 0;
    for (int k = 0; k < 3; ++k) fixed += (a[k] == b[k] && (a[k] == 0 || a[k] == 1));
    EXPECT_EQ(fixed, 2) << a.transpose() << " / " << b.transpose();
    crease_length += (a - b).norm();
  }
  EXPECT_NEAR(crease_length, 12.0, 1e-9);
  EXPECT_EQ(r.stats.feature_corners, 8u);
}

// A closed cylinder with fan caps, as CAD exports write it: its two rims are circular creases without
// corners. They stay on the circles, and the caps stay flat.
TEST(Features, CylinderKeepsItsRims) {
  const Mesh input = test::make_mesh(test::fan_capped_cylinder(48, 1.0, 2.0));
  const double l = 0.02 * std::sqrt(12.0);  // 2 % of the bounding-box diagonal
  RemeshOptions o;
  o.emin = 0.8 * l;
  o.emax = 1.2 * l;
  o.features = detect(-1, -1);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u) << "o_enforce " << r.stats.o_enforce;
  EXPECT_EQ(r.stats.feature_corners, 0u);
  std::size_t rim = 0;
  for (std::uint32_t v = 0; v < r.mesh.vertex_capacity(); ++v) {
    const Vec3& p = r.mesh.position(VertexId(v));
    const double radius = std::hypot(p.x(), p.y());
    const bool on_cap = std::abs(p.z()) < 1e-9 || std::abs(p.z() - 2) < 1e-9;
    EXPECT_TRUE(on_cap || radius > 1 - 0.01) << p.transpose();  // side vertices on the faceted side
    if (r.mesh.vertex_flags(VertexId(v)) & kVertexFeature) {
      ++rim;
      EXPECT_TRUE(on_cap) << p.transpose();
      EXPECT_GT(radius, 1 - 0.01) << p.transpose();  // on the 48-gon: cos(3.75°) <= radius <= 1
    }
  }
  // Each rim, about 2·pi long, has an edge of about 1.0·l per vertex.
  EXPECT_GT(rim, std::size_t(2 * 2 * M_PI / o.emax));
  EXPECT_LT(rim, std::size_t(2 * 2 * M_PI / o.emin) + 2);
  EXPECT_NEAR(surface_area(r.mesh) / surface_area(input), 1.0, 0.01);
}

// The library's way to give features: FeatureOptions::edges, as pairs of input vertex ids. The 12 cube
// edges given so (no detection) keep the cube as detection does; a pair that is no edge, or a vertex that
// is not one, is refused with an InputError naming it.
TEST(Features, UserEdgesInTheOptionsKeepTheCube) {
  const Mesh input = test::make_mesh(test::box(1, 1, 1, 1));
  RemeshOptions o;
  o.emin = 0.04;
  o.emax = 0.06;
  for (std::uint32_t a = 0; a < input.vertex_capacity(); ++a)
    input.for_each_neighbor(VertexId(a), [&](VertexId b) {
      const Vec3 d = input.position(b) - input.position(VertexId(a));
      const auto axes = (d.array() != 0).count();
      if (a < b.idx() && axes == 1) o.features.edges.push_back({VertexId(a), b});  // not a face diagonal
    });
  ASSERT_EQ(o.features.edges.size(), 12u);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.stats.user_feature_edges, 12u);
  EXPECT_EQ(r.stats.detected_feature_edges, 0u);
  EXPECT_EQ(r.stats.feature_corners, 8u);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  EXPECT_NEAR(surface_area(r.mesh), 6.0, 1e-9);
  // The output's curves are the input's: within rounding both ways, the whole length covered.
  const auto& f = r.stats.feature_fidelity;
  EXPECT_NEAR(f.input_length, 12.0, 1e-9);
  EXPECT_NEAR(f.output_length, 12.0, 1e-9);
  EXPECT_LT(f.output_to_input_max, 1e-12)
      << r.stats.o_iter << " " << r.stats.o_cpp << " " << r.stats.o_enforce << " moves " << r.stats.enforce.moves
      << " rounds " << r.stats.enforce.rounds << " untangle " << r.stats.untangle.before << " best "
      << r.stats.best_iteration;
  EXPECT_LT(f.input_to_output_max, 1e-12);
  EXPECT_DOUBLE_EQ(f.covered, 1.0);
  EXPECT_EQ(f.edges_outside, 0u);

  RemeshOptions diagonal_missing = o;
  VertexId far;  // a vertex that shares no edge with vertex 0
  for (std::uint32_t v = 1; v < input.vertex_capacity(); ++v)
    if (!input.find_edge(VertexId(0), VertexId(v)).valid()) far = VertexId(v);
  ASSERT_TRUE(far.valid());
  diagonal_missing.features.edges = {{VertexId(0), far}};
  EXPECT_THROW(remesh(input, diagonal_missing), InputError);
  RemeshOptions no_vertex = o;
  no_vertex.features.edges.clear();
  no_vertex.features.corners = {VertexId(8)};
  EXPECT_THROW(remesh(input, no_vertex), InputError);
}

// FeatureOptions::corners: a vertex in the middle of a flat square stays where it is, locked like the
// caller's own locks, while the rest is remeshed.
TEST(Features, UserCornersStayInPlace) {
  const Mesh input = test::make_mesh(test::grid(4, 4, 0.25));
  const VertexId middle(12);  // (0.5, 0.5): row 2, column 2 of the 5 x 5 vertices
  ASSERT_EQ(input.position(middle), Vec3(0.5, 0.5, 0));
  RemeshOptions o;
  o.emin = 0.04;
  o.emax = 0.06;
  o.features.corners = {middle};
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.stats.user_corners, 1u);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  std::size_t found = 0;
  for (std::uint32_t v = 0; v < r.mesh.vertex_capacity(); ++v)
    if (r.mesh.position(VertexId(v)) == Vec3(0.5, 0.5, 0)) {
      ++found;
      EXPECT_TRUE(r.mesh.vertex_flags(VertexId(v)) & kVertexLocked);
    }
  EXPECT_EQ(found, 1u);
}

// A feature loop shorter than 3·emin cannot be followed by three edges of the interval: it is not kept
// (and counted), while a longer loop on the same plane is kept with its length covered.
/// A 5 x 5 square (cells of 0.25) with two user-given feature loops, at [0.4, 0.6].
RemeshOptions two_loops() {
  const auto at = [](int x, int y) { return VertexId(std::uint32_t(y * 21 + x)); };
  RemeshOptions o;
  o.emin = 0.4;
  o.emax = 0.6;
  // The border of cell (4, 4): length 1 < 3·emin = 1.2.
  for (const auto& [a, b] : std::vector<std::pair<VertexId, VertexId>>{
           {at(4, 4), at(5, 4)}, {at(5, 4), at(5, 5)}, {at(5, 5), at(4, 5)}, {at(4, 5), at(4, 4)}})
    o.features.edges.push_back({a, b});
  // The border of the 4 x 4 cells from (10, 10): length 4, sides of two edges of 0.5 between its corners.
  for (int k = 0; k < 4; ++k) {
    o.features.edges.push_back({at(10 + k, 10), at(11 + k, 10)});
    o.features.edges.push_back({at(14, 10 + k), at(14, 11 + k)});
    o.features.edges.push_back({at(11 + k, 14), at(10 + k, 14)});
    o.features.edges.push_back({at(10, 11 + k), at(10, 10 + k)});
  }
  return o;
}

TEST(Features, LoopShorterThanThreeEminIsNotKept) {
  const Mesh input = test::make_mesh(test::grid(20, 20, 0.25));
  const RemeshOptions o = two_loops();
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.stats.short_feature_loops, 1u);
  EXPECT_EQ(r.stats.feature_edges, 16u);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  const auto& f = r.stats.feature_fidelity;
  EXPECT_NEAR(f.input_length, 4.0, 1e-9);
  EXPECT_LT(f.output_to_input_max, 1e-12)
      << r.stats.o_iter << " " << r.stats.o_cpp << " " << r.stats.o_enforce << " moves " << r.stats.enforce.moves
      << " rounds " << r.stats.enforce.rounds << " untangle " << r.stats.untangle.before << " best "
      << r.stats.best_iteration;
  EXPECT_DOUBLE_EQ(f.covered, 1.0);
  EXPECT_EQ(f.edges_outside, 0u);
}

// The reference is replaced (p = 3), so the enforcement works on the input surface built again: borrowed
// or taken over, that surface has the run's features, and the output is the same.
TEST(Features, BorrowedAndTakenOverInputsKeepTheSameCurves) {
  const Mesh input = test::make_mesh(test::grid(20, 20, 0.25));
  RemeshOptions o = two_loops();
  o.relax_period = 3;
  o.iterations = 10;
  const RemeshResult borrowed = remesh(input, o);
  Mesh copy = input;
  const RemeshResult taken = remesh(std::move(copy), o);
  ASSERT_MESH_VALID(borrowed.mesh);
  EXPECT_GT(borrowed.stats.enforce.rounds, 0) << "the test should reach the enforcement";
  EXPECT_TRUE(std::ranges::equal(borrowed.mesh.corner_vertices(), taken.mesh.corner_vertices()));
  EXPECT_TRUE(std::ranges::equal(borrowed.mesh.positions(), taken.mesh.positions()));
  EXPECT_DOUBLE_EQ(borrowed.stats.feature_fidelity.covered, 1.0);
  EXPECT_LT(borrowed.stats.feature_fidelity.output_to_input_max, 1e-12);
}

// A scan comes out by default exactly as it does with detection off: the bunny at L = 0.5 % of the diagonal
// has 110 edges sharper than 60°, in pieces shorter than 10·emax but one, whose flanks are rough (a median
// flank angle of 45°), so none is kept.
TEST(Features, TheBunnyComesOutByDefaultAsWithoutFeatures) {
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "bunny.ply").soup).mesh;
  const double l = 0.005 * test::bbox_diagonal(input);
  RemeshOptions on;
  on.emin = 0.8 * l;
  on.emax = 1.2 * l;
  on.iterations = 20;
  RemeshOptions off = on;
  off.features.detect = false;
  const RemeshResult with = remesh(input, on), without = remesh(input, off);
  EXPECT_EQ(with.stats.feature_edges, 0u);
  EXPECT_GT(with.stats.dropped_feature_edges, 0u);
  EXPECT_GT(with.stats.rough_feature_edges, 0u);
  EXPECT_TRUE(std::ranges::equal(with.mesh.corner_vertices(), without.mesh.corner_vertices()));
  EXPECT_TRUE(std::ranges::equal(with.mesh.positions(), without.mesh.positions()));
}

// Camelhead at L = 1 % with 60° creases: the return of the post-processing's off-surface vertices onto the
// input put faces through their neighbours (7 intersecting pairs left, 2 more than the input has); a return
// that would cross a face within two rings is not made.
TEST(Features, TheReturnToTheSurfaceCrossesNothing) {
  const RemeshResult r = test::camelhead_with_creases(0.008, 0.012);
  // The input crosses itself in 5 pairs (at the lip, a fold thinner than emin); the output may not add any.
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "camelhead.off").soup).mesh;
  EXPECT_LE(find_self_intersections(r.mesh).count(), find_self_intersections(input).count());
}

/// The crease ends of `mesh` (off the boundary, one feature edge) that lie closer than `distance` to a vertex
/// of another feature curve: one not reached from the end along two feature edges.
std::size_t ends_near_other_curves(const Mesh& mesh, double distance) {
  const auto feature_neighbours = [&](VertexId v) {
    std::vector<VertexId> out;
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      if (mesh.halfedge_flags(h) & kEdgeFeature) out.push_back(mesh.to_vertex(h));
    });
    return out;
  };
  std::vector<VertexId> curve;
  for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi)
    if (!mesh.is_deleted(VertexId(vi)) && !feature_neighbours(VertexId(vi)).empty()) curve.push_back(VertexId(vi));
  std::size_t near = 0;
  for (const VertexId v : curve) {
    const std::vector<VertexId> first = feature_neighbours(v);
    if (first.size() != 1 || mesh.is_boundary(v)) continue;
    std::vector<VertexId> own{v, first[0]};
    for (const VertexId w : feature_neighbours(first[0])) own.push_back(w);
    near += std::ranges::any_of(curve, [&](VertexId u) {
      return std::ranges::find(own, u) == own.end() && (mesh.position(u) - mesh.position(v)).norm() < distance;
    });
  }
  return near;
}

// The cheese at L = 0.5 % of its diagonal (0.1732): hole rims that run into a box edge stop 0.38·emin short
// of it, their last edge folding by 59°, below the 60° of detection. Left so, each end is a corner that edges
// of the interval cannot pass (the enforcement left one edge outside there and ran again without its
// crossing guard). Joined, no crease ends that close to another curve.
TEST(Features, ACreaseEndingNextToAnotherIsJoinedToIt) {
  const Mesh base = build_mesh(read_mesh(test::data_dir() / "cheese.ply").soup).mesh;
  const double l = 0.005 * 0.1732, emin = 0.8 * l, emax = 1.2 * l;
  FeatureOptions o = detect(5 * emax, 2 * emin);
  o.join_angle = 0;
  Mesh unjoined = base;
  const FeatureMarks without = mark_features(unjoined, o);
  EXPECT_EQ(without.joined_ends, 0u);
  EXPECT_GE(ends_near_other_curves(unjoined, 0.5 * emin), 12u);
  o.join_angle = -1;  // half the crease angle
  o.join_length = 2 * emin;
  Mesh joined = base;
  const FeatureMarks with = mark_features(joined, o);
  EXPECT_GE(with.joined_ends, 12u);
  EXPECT_EQ(with.edges, without.edges + with.joined_ends);
  EXPECT_EQ(ends_near_other_curves(joined, 0.5 * emin), 0u);
}

// Cone tips (find_cone_tips): a sphere with one vertex pulled out to three times its radius has one tip,
// there; the sphere itself has none (its deficit is spread over the whole surface), and neither has a box,
// whose corners turn by 90° each, below the 100° of the default; at 80° its 8 corners are tips.
TEST(Features, ConeTipsAreThePointsOfSpikes) {
  Mesh sphere = test::make_mesh(test::icosphere(3));
  EXPECT_TRUE(find_cone_tips(sphere, 0.3, 100, 0.5, {}).empty());
  const VertexId spike(7);
  sphere.position(spike) *= 3.0;
  const std::vector<VertexId> tips = find_cone_tips(sphere, 0.3, 100, 0.5, {});
  ASSERT_EQ(tips.size(), 1u);
  EXPECT_EQ(tips[0], spike);
  EXPECT_TRUE(find_cone_tips(sphere, 0.3, 100, 0.5, {sphere.position(spike)}).empty()) << "a corner there already";
  const Mesh box = test::make_mesh(test::box(1, 1, 1, 0.25));
  EXPECT_TRUE(find_cone_tips(box, 0.1, 100, 0.5, {}).empty());
  EXPECT_EQ(find_cone_tips(box, 0.1, 80, 0.5, {}).size(), 8u);
}

// Rocker-arm at L = 0.5 % of its diagonal: two spikes on its rim turn by 121° and 113° within emin / 2, and
// edges of the interval cut their points off (the farthest input point from the output, 0.39 % of the
// diagonal, was one of them). Kept in place as cone tips, both are vertices of the output.
TEST(Features, RockerArmKeepsThePointsOfItsSpikes) {
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "rocker-arm.ply").soup).mesh;
  RemeshOptions o;
  o.emin = 0.004 * test::bbox_diagonal(input);
  o.emax = 0.006 * test::bbox_diagonal(input);
  o.iterations = 30;
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  EXPECT_EQ(r.stats.cone_tips, 2u);
  for (const std::uint32_t tip : {9541u, 9660u}) {
    const Vec3& p = input.position(VertexId(tip));
    EXPECT_TRUE(std::ranges::any_of(r.mesh.positions(), [&](const Vec3& q) { return q == p; }))
        << "input vertex " << tip << " is not an output vertex";
  }
}

// FeatureOptions::min_wedge_angle on fandisk (L = 1 % of its diagonal, 7.616): a crease turns back at 19°
// next to a corner there. Once the wedges are opened, no vertex has two feature edges closer in direction
// than the angle, and exactly the unmarked edges are missing.
TEST(Features, NarrowWedgesAreOpened) {
  Mesh base = build_mesh(read_mesh(test::data_dir() / "fandisk.ply").soup).mesh;
  const double l = 0.01 * 7.616, emin = 0.8 * l, emax = 1.2 * l;
  FeatureOptions o = detect(5 * emax, 2 * emin);
  Mesh plain = base;
  const FeatureMarks without = mark_features(plain, o);
  EXPECT_EQ(without.opened_wedges, 0u);
  o.min_wedge_angle = 2 * std::asin(emin / (2 * emax)) * 180 / M_PI;
  o.wedge_clearance = 2 * emax;
  Mesh opened = base;
  const FeatureMarks with = mark_features(opened, o);
  EXPECT_GE(with.opened_wedges, 1u);
  EXPECT_EQ(with.edges + with.wedge_edges, without.edges);
  const double cos_min = std::cos(o.min_wedge_angle * M_PI / 180);
  for (std::uint32_t vi = 0; vi < opened.vertex_capacity(); ++vi) {
    std::vector<Vec3> dirs;
    opened.for_each_outgoing(VertexId(vi), [&](HalfedgeId h) {
      if (opened.halfedge_flags(h) & kEdgeFeature)
        dirs.push_back((opened.position(opened.to_vertex(h)) - opened.position(VertexId(vi))).normalized());
    });
    for (std::size_t a = 0; a < dirs.size(); ++a)
      for (std::size_t b = a + 1; b < dirs.size(); ++b) EXPECT_LE(dirs[a].dot(dirs[b]), cos_min) << "vertex " << vi;
  }
}

}  // namespace
}  // namespace evenmesh
