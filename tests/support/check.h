#pragma once
// Assertions shared by the tests.

#include "engine/mesh/build.h"
#include "engine/mesh/validate.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace evenmesh::test {

/// Success, or failure carrying the invariant checker's findings.
inline ::testing::AssertionResult is_valid(const Mesh& mesh) {
  const ValidationReport report = validate(mesh);
  if (report.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "mesh is invalid:\n" << report.to_string();
}

/// The same vertices, positions and faces, bit for bit (what "the same output" means in the tests).
inline ::testing::AssertionResult same_mesh(const Mesh& a, const Mesh& b) {
  if (a.num_vertices() != b.num_vertices() || a.num_faces() != b.num_faces())
    return ::testing::AssertionFailure() << a.num_vertices() << " / " << a.num_faces() << " against "
                                         << b.num_vertices() << " / " << b.num_faces() << " vertices / faces";
  if (!std::equal(a.corner_vertices().begin(), a.corner_vertices().end(), b.corner_vertices().begin()))
    return ::testing::AssertionFailure() << "the faces differ";
  if (!std::equal(a.positions().begin(), a.positions().end(), b.positions().begin()))
    return ::testing::AssertionFailure() << "the positions differ";
  return ::testing::AssertionSuccess();
}

/// Builds a mesh from a soup that is known to be a clean 2-manifold.
inline Mesh make_mesh(const TriangleSoup& soup) { return build_mesh(soup).mesh; }

/// The diagonal of the bounding box of the mesh's vertex slots, as `--relative-to bbox-diagonal` takes it
/// (an interval given as factors of it must be the same product to give the same run).
inline double bbox_diagonal(const Mesh& mesh) {
  Vec3 lo = Vec3::Constant(1e300), hi = -lo;
  for (const Vec3& p : mesh.positions()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace evenmesh::test

/// Checks every mesh invariant; both accept `<< "context"`.
#define EXPECT_MESH_VALID(mesh) EXPECT_TRUE(::evenmesh::test::is_valid(mesh))
#define ASSERT_MESH_VALID(mesh) ASSERT_TRUE(::evenmesh::test::is_valid(mesh))
