#include "engine/remesh/projection.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/geometry/self_intersection.h"
#include "engine/mesh/snapshot.h"
#include "engine/remesh/features.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <utility>

namespace evenmesh {
namespace {

bool same_bits(const ClosestHit& a, const ClosestHit& b) {
  const auto same = [](const Vec3& x, const Vec3& y) {
    for (int k = 0; k < 3; ++k)
      if (std::bit_cast<std::uint64_t>(x[k]) != std::bit_cast<std::uint64_t>(y[k])) return false;
    return true;
  };
  return a.face == b.face && std::bit_cast<std::uint64_t>(a.distance) == std::bit_cast<std::uint64_t>(b.distance) &&
         same(a.point, b.point) && same(a.barycentric, b.barycentric);
}

/// A tube: a closed surface would not exercise the boundary polyline the shared surface takes from the mesh.
Mesh wavy_tube() {
  TriangleSoup s = test::tube(48, 24);
  for (Vec3& p : s.positions) p += 0.05 * std::sin(5 * p.z()) * Vec3(p.x(), p.y(), 0);
  return test::make_mesh(s);
}

TEST(ReferenceSurface, SharingASnapshotGivesTheSameProjection) {
  // The remesher builds its references on a snapshot it keeps anyway (the input, the best iteration) instead
  // of a copy: the walk, the BVH queries and the projection must not notice.
  const Mesh mesh = wavy_tube();
  const MeshSnapshot snapshot(mesh);
  const ReferenceSurface copied(mesh), shared(mesh, snapshot);
  EXPECT_LT(shared.memory_bytes(), copied.memory_bytes());
  EXPECT_EQ(shared.triangles().positions().data(), snapshot.soup()->positions.data());
  // ... and rebuilt later from the snapshot and the twins alone (the boundary read from the twins).
  const ReferenceSurface rebuilt(snapshot, shared.twins());
  EXPECT_EQ(rebuilt.twins(), shared.twins());
  EXPECT_EQ(rebuilt.boundary().num_segments(), copied.boundary().num_segments());

  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint32_t> face(0, mesh.num_faces() - 1);
  std::normal_distribution<double> jitter(0.0, 0.05);
  int mismatches = 0;
  for (int i = 0; i < 3000; ++i) {
    const FaceId start(face(rng));
    const Vec3 p = mesh.position(mesh.face_vertex(start, 0)) + Vec3(jitter(rng), jitter(rng), jitter(rng));
    for (const ReferenceSurface* other : {&shared, &rebuilt}) {
      mismatches += !same_bits(copied.closest_point_near(p, start), other->closest_point_near(p, start));
      mismatches += !same_bits(copied.triangles().closest_point(p), other->triangles().closest_point(p));
    }
  }
  EXPECT_EQ(mismatches, 0);

  // Projecting a perturbed copy of the mesh onto either surface moves every vertex to the same bits.
  Mesh a = mesh;
  for (std::uint32_t v = 0; v < a.vertex_capacity(); ++v)
    a.position(VertexId(v)) += Vec3(jitter(rng), jitter(rng), jitter(rng)) * 0.2;
  std::vector<Vec3> normals;
  compute_vertex_normals(a, NormalWeighting::kAngle, normals);
  for (const ProjectionMode mode : {ProjectionMode::kClosestPoint, ProjectionMode::kNormalRay}) {
    ProjectionOptions options;
    options.mode = mode;
    Mesh pa = a;
    const ProjectionStats sa = project_to_reference(pa, copied, normals, options, BoundaryMode::kResample, 0.2);
    EXPECT_GT(sa.boundary, 0u);
    for (const ReferenceSurface* other : {&shared, &rebuilt}) {
      Mesh pb = a;
      const ProjectionStats sb = project_to_reference(pb, *other, normals, options, BoundaryMode::kResample, 0.2);
      EXPECT_EQ(sa.ray_fallbacks, sb.ray_fallbacks);
      for (std::uint32_t v = 0; v < pa.vertex_capacity(); ++v)
        ASSERT_EQ(pa.position(VertexId(v)), pb.position(VertexId(v))) << "vertex " << v;
    }
  }
}

TEST(ReferenceSurface, SharingTheSnapshotOfAnotherMeshIsRefused) {
  const Mesh mesh = wavy_tube();
  const MeshSnapshot other(test::make_mesh(test::icosphere(2)));
  EXPECT_THROW(ReferenceSurface(mesh, other), InternalError);
  EXPECT_THROW(ReferenceSurface(mesh, MeshSnapshot()), InternalError);
  EXPECT_THROW(ReferenceSurface(other, ReferenceSurface(mesh).twins()), InternalError);
  EXPECT_THROW(ReferenceSurface(other, nullptr), InternalError);
}

// A crease vertex farther from its curve than the projection's reach (max_ray / 4) still goes back onto it
// when the point lies between its two curve neighbours; a point on another crease, outside that lens, is
// not taken.
TEST(Projection, AFeatureVertexOffItsCreaseGoesBackBetweenItsNeighbours) {
  Mesh cube = test::make_mesh(test::box(1, 1, 1, 0.25));
  FeatureOptions detect;
  detect.detect = true;
  detect.min_curve_length = 0;
  detect.min_corner_spacing = 0;
  mark_features(cube, detect);
  const ReferenceSurface reference(cube);
  VertexId v;
  for (std::uint32_t i = 0; i < cube.vertex_capacity(); ++i)
    if (cube.position(VertexId(i)) == Vec3(0, 0, 0.5)) v = VertexId(i);
  ASSERT_TRUE(v.valid());
  ASSERT_TRUE(cube.vertex_flags(v) & kVertexFeature);
  const double max_ray = 0.2;  // reach 0.05
  for (const auto& [offset, back] : {std::pair{Vec3(-0.07, -0.07, 0), true}, std::pair{Vec3(0, 0.75, 0), false}}) {
    Mesh mesh = cube;
    mesh.position(v) += offset;
    std::vector<Vec3> normals;
    compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
    project_to_reference(mesh, reference, normals, {}, BoundaryMode::kResample, max_ray);
    const Vec3 expected = back ? cube.position(v) : cube.position(v) + offset;
    EXPECT_LT((mesh.position(v) - expected).norm(), 1e-12) << offset.transpose();
  }
}

// A crease vertex of a unit grid (the row y = 3 is a feature curve) lifted 0.45 off its plane, with the
// interval [1.05, 1.5]: all the way back, its four axis edges would be 1.0 long, outside; so it goes back as
// far as its edges stay inside (a quarter of the way, the longest of the steps 15/16, ..., 1/16 that keeps
// them), and is counted as partly returned. An interior vertex there stays where it is.
TEST(Projection, ACreaseVertexThatCannotGoAllTheWayBackGoesPartOfIt) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const ReferenceSurface reference(mesh);
  Mesh interior = mesh;
  for (int i = 0; i < 6; ++i) {
    const HalfedgeId h = mesh.find_edge(VertexId(3 * 7 + i), VertexId(3 * 7 + i + 1));
    ASSERT_TRUE(h.valid());
    mesh.set_edge_flags(h, kEdgeFeature);
  }
  for (int i = 0; i <= 6; ++i) mesh.set_vertex_flags(VertexId(3 * 7 + i), kVertexFeature);
  const VertexId v(3 * 7 + 3);
  ASSERT_TRUE(mesh.on_curve(v));
  mesh.position(v).z() = 0.45;
  interior.position(VertexId(2 * 7 + 3)).z() = 0.45;
  std::vector<Vec3> interior_normals;
  compute_vertex_normals(interior, NormalWeighting::kAngle, interior_normals);
  const ReturnStats stays = return_to_reference(interior, reference, interior_normals, 1.05, 1.5);
  EXPECT_EQ(stays.off_surface, 1u);
  EXPECT_EQ(stays.returned + stays.partly_returned, 0u);
  EXPECT_EQ(interior.position(VertexId(2 * 7 + 3)).z(), 0.45);
  std::vector<Vec3> normals;
  compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
  const double emin = 1.05, emax = 1.5;
  const ReturnStats s = return_to_reference(mesh, reference, normals, emin, emax);
  EXPECT_EQ(s.off_surface, 1u);
  EXPECT_EQ(s.returned, 0u);
  EXPECT_EQ(s.partly_returned, 1u);
  EXPECT_GT(mesh.position(v).z(), 0.0);
  EXPECT_LT(mesh.position(v).z(), 0.45);
  EXPECT_NEAR(mesh.position(v).z(), 0.45 * 0.75, 1e-12);
  mesh.for_each_neighbor(v, [&](VertexId u) {
    const double l = (mesh.position(u) - mesh.position(v)).norm();
    EXPECT_TRUE(l >= emin && l <= emax) << l;
  });
}

// Every vertex of a sphere lifted a little off it in its own direction: all go back (the returns run in cells
// of a grid, the cells of a class in parallel), onto the surface, with the interval kept and no crossing,
// and the result is the same for 1 and 3 threads.
TEST(Projection, ReturnsRunInParallelWithTheSameResultForAnyThreadCount) {
  const Mesh sphere = test::make_mesh(test::icosphere(4));
  const ReferenceSurface reference(sphere);
  Mesh lifted = sphere;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> lift(-0.004, 0.004);
  for (std::uint32_t i = 0; i < lifted.vertex_capacity(); ++i) lifted.position(VertexId(i)) *= 1 + lift(rng);
  double shortest = 1e9, longest = 0;
  for (std::uint32_t hi = 0; hi < lifted.halfedge_capacity(); ++hi) {
    const double l = edge_length(lifted, HalfedgeId(hi));
    shortest = std::min(shortest, l);
    longest = std::max(longest, l);
  }
  const double emin = 0.9 * shortest, emax = 1.1 * longest;
  std::vector<Vec3> normals;
  compute_vertex_normals(lifted, NormalWeighting::kAngle, normals);
  Mesh one = lifted, three = lifted;
  const ReturnStats s1 = run_with_threads(1, [&] { return return_to_reference(one, reference, normals, emin, emax); });
  const ReturnStats s3 =
      run_with_threads(3, [&] { return return_to_reference(three, reference, normals, emin, emax); });
  EXPECT_EQ(s1.off_surface, lifted.num_vertices());
  EXPECT_EQ(s1.returned, s1.off_surface);
  EXPECT_EQ(s3.returned, s1.returned);
  for (std::uint32_t i = 0; i < one.vertex_capacity(); ++i) {
    const Vec3& p = one.position(VertexId(i));
    ASSERT_EQ(p, three.position(VertexId(i))) << i;
    EXPECT_LT(reference.triangles().closest_point(p).distance, 1e-12) << i;
  }
  for (std::uint32_t hi = 0; hi < one.halfedge_capacity(); ++hi) {
    const double l = edge_length(one, HalfedgeId(hi));
    EXPECT_TRUE(l >= emin && l <= emax) << l;
  }
  EXPECT_EQ(find_self_intersections(one).count(), 0u);
}

}  // namespace
}  // namespace evenmesh
