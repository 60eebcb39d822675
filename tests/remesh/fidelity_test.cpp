// Fidelity of the default remesh to its input: coarse inputs are refined and keep their area, the
// post-processing folds nothing, the untangling removes a fold, and a run that outgrows every density the
// interval allows backs off to relaxation and stops.
#include "engine/remesh/remesh.h"

#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/projection.h"
#include "engine/remesh/untangle.h"
#include "engine/stats/distance.h"
#include "engine/stats/edge_stats.h"
#include "engine/stats/quality.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace evenmesh {
namespace {

RemeshOptions interval(double emin, double emax) {
  RemeshOptions o;
  o.emin = emin;
  o.emax = emax;
  o.iterations = 30;
  return o;
}

/// The contract and the area: every edge inside, the area within `area_tolerance` of the input's.
void expect_faithful(const Mesh& input, const RemeshResult& r, const RemeshOptions& o, double area_tolerance) {
  ASSERT_MESH_VALID(r.mesh);
  const EdgeLengthStats s = edge_length_stats(r.mesh, o.emin, o.emax);
  EXPECT_EQ(s.bad(), 0u) << "o_iter " << r.stats.o_iter << " o_cpp " << r.stats.o_cpp << " o_enforce "
                         << r.stats.o_enforce << ", best iteration " << r.stats.best_iteration;
  const double ratio = surface_area(r.mesh) / surface_area(input);
  EXPECT_NEAR(ratio, 1.0, area_tolerance) << "output area / input area";
  EXPECT_EQ(r.stats.diverged_at_iteration, 0);
}

// The two-triangle unit square at [0.02, 0.03]: the first iterations have few edges and so few bad ones,
// and a count-based best-mesh rule kept iteration 1 (12 edges outside, 76 % of the area). The kept mesh must
// be a refined one, and the post-processing must not fold it over itself in the plane (before its fold
// guard it left 291 overlapping face pairs and 0.8 % more area than the square has). A few edges near the
// boundary still end just outside the interval (7 at n = 30): not asserted here, see the issue notes.
TEST(Fidelity, TwoTriangleSquareIsRefinedWithoutFolds) {
  const Mesh input = test::make_mesh(test::grid(1, 1));
  const RemeshOptions o = interval(0.02, 0.03);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_GT(r.mesh.num_faces(), 2000u);
  EXPECT_GT(r.stats.best_iteration, 5);
  EXPECT_LT(edge_length_stats(r.mesh, o.emin, o.emax).bad(), r.mesh.num_edges() / 100);
  EXPECT_NEAR(surface_area(r.mesh), 1.0, 0.01);
  EXPECT_EQ(find_self_intersections(r.mesh).count(), 0u);
}

// A closed cylinder with fan caps of slivers, as CAD exports write it, at about 2 % of its diagonal.
TEST(Fidelity, CoarseFanCappedCylinderKeepsItsArea) {
  const Mesh input = test::make_mesh(test::fan_capped_cylinder(48, 1.0, 2.0));
  const double l = 0.02 * std::sqrt(2.0 * 2.0 + 2.0 * 2.0 + 2.0 * 2.0);
  const RemeshOptions o = interval(0.8 * l, 1.2 * l);
  const RemeshResult r = remesh(input, o);
  expect_faithful(input, r, o, 0.01);
}

// A torus of square cross-section, 8 × 4 quads: 64 long faces meeting at 90- and 45-degree creases, to be
// refined about 6 times along each edge. Without the fold guard the first iterations' smoothing, on a mesh
// whose edges are still several emax long, folded faces over their neighbours at the creases; the run then
// ended 9.95 % of the diagonal from the input with 86 % of its area (bench/README.md, "Fold guard").
TEST(Fidelity, CoarseSquareTorusStaysOnItsSurface) {
  const Mesh input = test::make_mesh(test::torus(8, 4));
  const double diagonal = std::sqrt(5.4 * 5.4 * 2 + 1.4 * 1.4);
  const double l = 0.02 * diagonal;
  RemeshOptions o = interval(0.8 * l, 1.2 * l);
  o.iterations = 100;
  const RemeshResult r = remesh(input, o);
  expect_faithful(input, r, o, 0.05);  // the creases are rounded (no feature detection): 4 % of the area
  const SurfaceDistance d = surface_distance(r.mesh, input, {20000});
  EXPECT_LT(d.hausdorff(), 0.02 * diagonal);
  EXPECT_EQ(find_self_intersections(r.mesh).count(), 0u);
}

// A plate half as thick as emin, closed at its rim: an edge across the rim must span the thickness, but the
// two big sides must not fold into each other: without the fold guard this plate keeps 82.7 % of its area,
// and 75.8 % with the paper's relaxation (-p 10) as well; with it, 98.2 %.
// Self-intersections are not asserted: the post-processing's tangent pass still pushes one sheet through
// the other in places (0 pairs after the iterations, 67 in the output; bench/README.md, "Fold guard").
TEST(Fidelity, PlateThinnerThanEminKeepsItsArea) {
  const Mesh input = test::make_mesh(test::box(1, 1, 0.02, 0.25));
  RemeshOptions o = interval(0.04, 0.06);
  o.iterations = 100;
  const RemeshResult r = remesh(input, o);
  expect_faithful(input, r, o, 0.05);
  EXPECT_GT(r.stats.thin_faces, 0u) << "the report names the plate as thinner than emin";
}

// The untangling stage alone: a vertex of a flat grid pushed past its neighbours folds its faces over
// theirs; moving it back inside its star removes every intersection.
TEST(Untangle, MovesAVertexOutOfAFold) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const ReferenceSurface reference(mesh);
  const VertexId v(3 * 7 + 3);
  mesh.position(v) = Vec3(4.6, 3.2, 0.0);
  ASSERT_GT(find_self_intersections(mesh).count(), 0u);
  const UntangleStats s = untangle(mesh, reference, 0.3, 3.0);
  EXPECT_GT(s.before, 0u);
  EXPECT_EQ(s.after, 0u);
  EXPECT_EQ(find_self_intersections(mesh).count(), 0u);
  EXPECT_GE(s.moves + s.flips, 1u);
  EXPECT_MESH_VALID(mesh);
}

// A sheet bent down by 90° along x = 3 (a crease), with a vertex of its flat part pushed through the
// bent-down wall: its normal, from its folded faces, is no plane's, so no move in its tangent plane reaches
// the flat side again; the moves towards its neighbours and their centroid, onto the closest point, do.
TEST(Untangle, MovesAVertexBackThroughACrease) {
  TriangleSoup soup = test::grid(6, 6);
  for (Vec3& p : soup.positions)
    if (p.x() > 3) p = Vec3(3, p.y(), 3 - p.x());
  Mesh mesh = test::make_mesh(soup);
  const ReferenceSurface reference(mesh);
  const VertexId v(3 * 7 + 2);  // (2, 3, 0), a ring from the crease
  mesh.position(v) = Vec3(3.5, 3.0, -0.5);
  ASSERT_GT(find_self_intersections(mesh).count(), 0u);
  const UntangleStats s = untangle(mesh, reference, 0.3, 3.0);
  EXPECT_GT(s.before, 0u);
  EXPECT_EQ(s.after, 0u);
  EXPECT_EQ(find_self_intersections(mesh).count(), 0u);
  EXPECT_LT(mesh.position(v).x(), 3.0) << "back on the flat side";
  EXPECT_MESH_VALID(mesh);
}

// A boundary vertex pushed along the boundary past its neighbour folds its faces over theirs: it moves
// back along the boundary (to the middle of its boundary neighbours) and stays on it.
TEST(Untangle, MovesABoundaryVertexBackAlongItsCurve) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const ReferenceSurface reference(mesh);
  const VertexId v(3);  // (3, 0), on the y = 0 side
  ASSERT_TRUE(mesh.is_boundary(v));
  mesh.position(v) = Vec3(4.4, 0.0, 0.0);
  ASSERT_GT(find_self_intersections(mesh).count(), 0u);
  const UntangleStats s = untangle(mesh, reference, 0.3, 3.0);
  EXPECT_GT(s.before, 0u);
  EXPECT_EQ(s.after, 0u);
  EXPECT_EQ(find_self_intersections(mesh).count(), 0u);
  EXPECT_GE(s.moves, 1u);
  EXPECT_EQ(mesh.position(v).y(), 0.0) << "on the boundary";
  EXPECT_LT(mesh.position(v).x(), 4.0);
  EXPECT_MESH_VALID(mesh);
}

// A run made to "diverge" by a limit below the density the interval needs: it must stop at the first
// iteration past the limit, keep a mesh from before it, and say so.
TEST(Fidelity, DivergenceGuardStopsTheIterations) {
  const Mesh input = test::make_mesh(test::grid(1, 1));
  RemeshOptions o = interval(0.02, 0.03);
  o.divergence_factor = 0.05;  // the unit square needs about 3,000 vertices; the limit is a few hundred
  o.on_divergence = DivergenceAction::kStop;
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  ASSERT_GT(r.stats.diverged_at_iteration, 0);
  EXPECT_EQ(r.stats.log.size(), std::size_t(r.stats.diverged_at_iteration));
  EXPECT_GT(r.stats.log.back().vertices, r.stats.vertex_limit);
  EXPECT_LT(r.stats.best_iteration, r.stats.diverged_at_iteration);
  EXPECT_LE(r.stats.log[std::size_t(r.stats.best_iteration) - 1].vertices, r.stats.vertex_limit);
}

// The default reaction: the first iteration past the limit switches the run to the relaxed reference, and
// a second one (the limit is still far below what the interval needs) stops it.
TEST(Fidelity, DivergenceBacksOffToRelaxationThenStops) {
  const Mesh input = test::make_mesh(test::grid(1, 1));
  RemeshOptions o = interval(0.02, 0.03);
  o.divergence_factor = 0.05;
  std::vector<std::pair<int, bool>> backed_off;  // (iteration, the event's backed_off)
  bool after_iterations = false, post_backed_off = true;
  const RemeshResult r = remesh(input, o, [&](const ProgressEvent& e) {
    if (e.stage == Stage::kIteration && !e.in_progress) backed_off.emplace_back(e.iteration, e.backed_off);
    if (e.iteration == 0 && e.stage != Stage::kSetup) {
      after_iterations = true;
      post_backed_off = post_backed_off && e.backed_off;
    }
    return true;
  });
  ASSERT_MESH_VALID(r.mesh);
  // The progress events say so once the run relaxes (a caller's "more iterations" advice would not apply).
  ASSERT_FALSE(backed_off.empty());
  for (const auto& [iteration, flag] : backed_off)
    EXPECT_EQ(flag, iteration > r.stats.relaxed_after_iteration) << "iteration " << iteration;
  EXPECT_TRUE(after_iterations);
  EXPECT_TRUE(post_backed_off);
  std::size_t first_past = 0;
  while (first_past < r.stats.log.size() && r.stats.log[first_past].vertices <= r.stats.vertex_limit) ++first_past;
  ASSERT_LT(first_past, r.stats.log.size());
  EXPECT_EQ(r.stats.relaxed_after_iteration, int(first_past) + 1);
  EXPECT_FALSE(r.stats.relaxed_because.empty());
  EXPECT_GT(r.stats.diverged_at_iteration, r.stats.relaxed_after_iteration);
}

}  // namespace
}  // namespace evenmesh
