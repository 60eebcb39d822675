#pragma once
// Assertions shared by the tests.

#include "engine/mesh/build.h"
#include "engine/mesh/validate.h"

#include <gtest/gtest.h>

namespace evenmesh::test {

/// Success, or failure carrying the invariant checker's findings.
inline ::testing::AssertionResult is_valid(const Mesh& mesh) {
  const ValidationReport report = validate(mesh);
  if (report.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "mesh is invalid:\n" << report.to_string();
}

/// Builds a mesh from a soup that is known to be a clean 2-manifold.
inline Mesh make_mesh(const TriangleSoup& soup) { return build_mesh(soup).mesh; }

}  // namespace evenmesh::test

/// Checks every mesh invariant; both accept `<< "context"`.
#define EXPECT_MESH_VALID(mesh) EXPECT_TRUE(::evenmesh::test::is_valid(mesh))
#define ASSERT_MESH_VALID(mesh) ASSERT_TRUE(::evenmesh::test::is_valid(mesh))
