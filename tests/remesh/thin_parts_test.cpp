// Thin parts of a reference surface: a face's distance to the nearest face facing against it, against a
// brute force over all faces, and none on a sphere whose far side is beyond the radius.
#include "engine/remesh/thin_parts.h"

#include "engine/geometry/triangle.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace evenmesh {
namespace {

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return (closest_point_on_triangle(p, a, b, c).point - p).norm();
}

TEST(ThinParts, PlateFacesSeeTheOtherSideAtItsThickness) {
  const double t = 0.02;
  const Mesh mesh = test::make_mesh(test::box(1.0, 1.0, t, 0.1));
  const ReferenceSurface reference(mesh);
  const ThinParts parts = find_thin_parts(reference, 0.05);
  ASSERT_EQ(parts.opposite_distance.size(), mesh.num_faces());
  std::size_t thin = 0;
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    const FaceId fid(f);
    const Vec3 a = mesh.position(mesh.face_vertex(fid, 0)), b = mesh.position(mesh.face_vertex(fid, 1)),
               c = mesh.position(mesh.face_vertex(fid, 2));
    const Vec3 n = triangle_normal(a, b, c), centroid = (a + b + c) / 3;
    // Brute force: the nearest face whose normal is within 60 degrees of -n.
    double expected = std::numeric_limits<double>::infinity();
    for (std::uint32_t g = 0; g < mesh.num_faces(); ++g) {
      const FaceId gid(g);
      const Vec3 ga = mesh.position(mesh.face_vertex(gid, 0)), gb = mesh.position(mesh.face_vertex(gid, 1)),
                 gc = mesh.position(mesh.face_vertex(gid, 2));
      if (triangle_normal(ga, gb, gc).dot(-n) < 0.5) continue;
      expected = std::min(expected, point_triangle_distance(centroid, ga, gb, gc));
    }
    if (expected > 0.05) {
      EXPECT_EQ(parts.opposite_distance[f], std::numeric_limits<float>::infinity()) << "face " << f;
    } else {
      EXPECT_NEAR(parts.opposite_distance[f], expected, 1e-6) << "face " << f;
      ++thin;
    }
    // The two big sides are at the plate's thickness from each other.
    if (std::abs(n.z()) > 0.99) {
      EXPECT_NEAR(parts.opposite_distance[f], t, 1e-6) << "face " << f;
    }
  }
  EXPECT_GT(thin, mesh.num_faces() / 2);
  EXPECT_TRUE(parts.any());
  const ThinAreaStats area = thin_area(reference, parts, 0.03);
  EXPECT_GE(area.area, 2.0 - 1e-9);  // both big sides, at least
}

TEST(ThinParts, SphereHasNoneWithinLessThanItsDiameter) {
  const Mesh mesh = test::make_mesh(test::icosphere(3, 1.0));
  const ReferenceSurface reference(mesh);
  const ThinParts parts = find_thin_parts(reference, 1.5);
  EXPECT_FALSE(parts.any());
  EXPECT_EQ(thin_area(reference, parts, 1.5).faces, 0u);
  // With a radius past the diameter every face sees the far side: the faces within 60 degrees of facing
  // against it form a cap whose rim is 120 degrees away, a chord of sqrt(3) (a little less on the faceted
  // sphere, where a facing face's edge reaches past the rim).
  const ThinParts far = find_thin_parts(reference, 2.5);
  for (float d : far.opposite_distance) {
    EXPECT_GT(d, 1.6);
    EXPECT_LT(d, std::sqrt(3.0) + 0.01);
  }
}

}  // namespace
}  // namespace evenmesh
