// The whole-model tier: real models remeshed at the resolutions the benchmarks use (L = 0.5 to 1 % of the
// diagonal), each repeating on a whole model what smaller tests check on small ones. Each takes from 10 s to
// a minute here and 10 to 20 times as long on CI's shared machines, so they carry the CTest label `model`
// and run with `tools/test.sh --models`, not in the default suite (README.md, "Tests").
#include "engine/geometry/self_intersection.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "tests/remesh/camelhead.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

// The cheese (genus 133, 90° creases at its hole rims) at L = 1 % of its diagonal, default options: the
// enforcement's region solves put faces through their neighbours at the rims, and the output had 3
// intersecting pairs (the input has none); its crossing guard now undoes those moves too.
TEST(Fidelity, TheCheeseComesOutWithoutSelfIntersections) {
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "cheese.ply").soup).mesh;
  RemeshOptions o;  // as `--relative-to bbox-diagonal --emin 0.008 --emax 0.012` gives them
  o.emin = 0.008 * test::bbox_diagonal(input);
  o.emax = 0.012 * test::bbox_diagonal(input);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  ASSERT_EQ(find_self_intersections(input).count(), 0u);
  EXPECT_EQ(find_self_intersections(r.mesh).count(), 0u);
}

// The same with creases kept (`--feature-angle 60`): there a move can cross faces many rings away (the
// hole rims fold the surface back within a few edges), and the return to the surface made 4 pairs that its
// two-ring check did not see; the whole-mesh check at creases puts those returns back.
TEST(Fidelity, TheCheeseWithCreasesComesOutWithoutSelfIntersections) {
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "cheese.ply").soup).mesh;
  RemeshOptions o;
  o.emin = 0.008 * test::bbox_diagonal(input);
  o.emax = 0.012 * test::bbox_diagonal(input);
  o.features.detect = true;  // at the default angle, 60°
  // Without the free mode's bound (EnforceOptions::free_max_offset), whose run returns nothing that
  // crosses: the case this guards is the unbounded free mode's.
  o.enforce.free_max_offset = 0;
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  EXPECT_GT(r.stats.returns_reverted, 0u) << "the case this guards";
  EXPECT_EQ(find_self_intersections(r.mesh).count(), 0u);
  // The curve fit: the hole rims' chords straddle the input's rims, so that 97 % of the input's crease
  // length lies within 0.05·L of an output crease (90 % with the crease vertices on the input's creases).
  EXPECT_GT(r.stats.curve_fit_moves, 0u);
  EXPECT_GT(r.stats.feature_fidelity.covered, 0.95);
}

// The cheese at L = 1.5 % of its diagonal, default options: the run backs off to relaxation, 30 % of the
// edges are outside after the iterations, and the tangent pass's region solves made 3,382 crossing pairs,
// of which the output kept 487 (the enforcement's unguarded attempts made more). The careful
// post-processing puts the pass's crossings back and takes back the unguarded attempts that gain nothing:
// 21 pairs are left, every edge inside. The bound below (50) is a regression bound, not the figure.
TEST(Fidelity, TheCheeseAtOneAndAHalfPercentKeepsFewCrossings) {
  const Mesh input = build_mesh(read_mesh(test::data_dir() / "cheese.ply").soup).mesh;
  RemeshOptions o;
  o.emin = 0.012 * test::bbox_diagonal(input);
  o.emax = 0.018 * test::bbox_diagonal(input);
  const RemeshResult r = remesh(input, o);
  ASSERT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, o.emin, o.emax).bad(), 0u);
  EXPECT_GT(r.stats.constrained.crossing_reverts, 0u) << "the case this guards";
  EXPECT_FALSE(r.stats.plain_post_process);
  EXPECT_LT(find_self_intersections(r.mesh).count(), 50u);
}

// Camelhead at L = 0.5 % of its diagonal with 60° creases: the guarded enforcement used to leave one edge
// outside (a crease edge a fifth of L long at a corner by the mouth), and the whole chain then ran again from
// its start without the crossing guard, leaving 4 self-intersections more than the input's 5. The free
// mode's narrow guarded attempt (and, were it to leave the edge, the unguarded chain from where it stopped)
// fixes it without a crossing.
TEST(Features, CamelheadWithCreasesKeepsTheGuardsWork) {
  const RemeshResult r = test::camelhead_with_creases(0.004, 0.006);
  EXPECT_FALSE(r.stats.enforce.unguarded_retry);
  EXPECT_EQ(find_self_intersections(r.mesh).count(), 0u);  // the input has 5 of its own
}

}  // namespace
}  // namespace evenmesh
