// The sampled surface distance on cases whose answer is known, and its soup form against the mesh form.
#include "engine/stats/distance.h"

#include "engine/core/parallel.h"
#include "engine/mesh/build.h"
#include "engine/mesh/snapshot.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh {
namespace {

// Two parallel copies of a grid half a unit apart: every sample of either lies exactly 0.5 from the other.
TEST(SurfaceDistance, ParallelGridsAreTheirOffsetApart) {
  const TriangleSoup soup = test::grid(6, 5);
  TriangleSoup lifted = soup;
  for (Vec3& p : lifted.positions) p.z() += 0.5;
  DistanceOptions options;
  options.samples_per_direction = 2000;
  const SurfaceDistance d = surface_distance(build_mesh(soup).mesh, build_mesh(lifted).mesh, options);
  EXPECT_NEAR(d.hausdorff(), 0.5, 1e-12);
  EXPECT_NEAR(d.mean(), 0.5, 1e-12);
  EXPECT_NEAR(d.a_to_b.rms, 0.5, 1e-12);
  EXPECT_EQ(d.a_to_b.samples, soup.positions.size() + 2000);
  EXPECT_EQ(d.b_to_a.samples, lifted.positions.size() + 2000);
}

// The maximum's place: a grid with one vertex lifted by 0.3 (a tent) against the flat grid. The tent's
// farthest point is its peak, a vertex, which is always a sample; the flat grid's farthest point from the tent
// lies where the tent is highest above it, within the peak's ring. The same place for any thread count.
TEST(SurfaceDistance, TheMaximumIsWhereTheSurfacesAreFarthestApart) {
  const TriangleSoup flat = test::grid(6, 6, 1.0 / 6);  // the unit square
  TriangleSoup tent = flat;
  std::size_t peak = 0;
  for (std::size_t i = 0; i < tent.positions.size(); ++i)
    if ((tent.positions[i] - Vec3(0.5, 0.5, 0)).norm() < (tent.positions[peak] - Vec3(0.5, 0.5, 0)).norm()) peak = i;
  tent.positions[peak].z() += 0.3;
  DistanceOptions options;
  options.samples_per_direction = 20000;
  const Mesh a = build_mesh(tent).mesh, b = build_mesh(flat).mesh;
  const SurfaceDistance d = surface_distance(a, b, options);
  EXPECT_EQ(d.a_to_b.max_at, tent.positions[peak]);
  EXPECT_NEAR(d.a_to_b.max, 0.3, 1e-12);
  EXPECT_LT((d.b_to_a.max_at - flat.positions[peak]).norm(), 1.0 / 6);
  for (int threads : {1, 2}) {
    const SurfaceDistance again = run_with_threads(threads, [&] { return surface_distance(a, b, options); });
    EXPECT_EQ(again.a_to_b.max_at, d.a_to_b.max_at);
    EXPECT_EQ(again.b_to_a.max_at, d.b_to_a.max_at);
  }
}

// The remesher's report measures against its input's snapshot soup instead of a restored mesh: the same
// numbers, bit for bit, and the same for any thread count.
TEST(SurfaceDistance, TheSoupOfASnapshotGivesTheMeshesResult) {
  const Mesh a = build_mesh(test::icosphere(3)).mesh;
  TriangleSoup jittered = test::icosphere(2);
  for (std::size_t i = 0; i < jittered.positions.size(); ++i) jittered.positions[i] *= 1.0 + 0.01 * double(i % 7);
  const Mesh b = build_mesh(jittered).mesh;
  DistanceOptions options;
  options.samples_per_direction = 5000;
  const SurfaceDistance with_mesh = surface_distance(a, b, options);
  EXPECT_GT(with_mesh.hausdorff(), 0.0);
  const MeshSnapshot snapshot(b);
  for (int threads : {1, 2}) {
    const SurfaceDistance with_soup =
        run_with_threads(threads, [&] { return surface_distance(a, snapshot.soup(), options); });
    EXPECT_EQ(with_soup.a_to_b.max, with_mesh.a_to_b.max);
    EXPECT_EQ(with_soup.a_to_b.mean, with_mesh.a_to_b.mean);
    EXPECT_EQ(with_soup.a_to_b.rms, with_mesh.a_to_b.rms);
    EXPECT_EQ(with_soup.b_to_a.max, with_mesh.b_to_a.max);
    EXPECT_EQ(with_soup.b_to_a.mean, with_mesh.b_to_a.mean);
    EXPECT_EQ(with_soup.b_to_a.rms, with_mesh.b_to_a.rms);
    EXPECT_EQ(with_soup.b_to_a.samples, with_mesh.b_to_a.samples);
  }
}

}  // namespace
}  // namespace evenmesh
