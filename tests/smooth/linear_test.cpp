#include "engine/smooth/linear.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <vector>

namespace evenmesh {
namespace {

// Small meshes throughout: the direct solvers' cost grows quickly with k, and the properties checked here do
// not depend on size.

std::vector<Smoother> linear_smoothers() {
  std::vector<Smoother> s = {Smoother::kLinearLdlt, Smoother::kLinearCg};
  if (linear_smoothing_has_cholmod()) s.push_back(Smoother::kLinearCholmod);
  return s;
}

SmoothingOptions with(Smoother smoother) {
  SmoothingOptions o;
  o.smoother = smoother;
  return o;
}

// Tight enough that CG agrees with the direct solvers far below the tolerances used in the comparisons.
LinearSystemOptions precise(LinearFormulation formulation = LinearFormulation::kExactLeastSquares) {
  LinearSystemOptions s;
  s.formulation = formulation;
  s.cg_tolerance = 1e-12;
  return s;
}

std::vector<Vec3> positions_of(const Mesh& mesh) { return {mesh.positions().begin(), mesh.positions().end()}; }

TEST(LinearSmoothing, DisplacementIsTangentialAndLowersTheLaplacianEnergy) {
  const TriangleSoup soup = test::jittered_sphere(3, 0.03, 1);
  for (const auto formulation : {LinearFormulation::kExactLeastSquares, LinearFormulation::kSoft}) {
    for (const Smoother smoother : linear_smoothers()) {
      Mesh mesh = test::make_mesh(soup);
      SmoothingScratch scratch;
      const LinearSmoothingStats st = linear_smoothing(mesh, 2, with(smoother), precise(formulation), scratch);
      std::vector<Vec3> normals;
      compute_vertex_normals(test::make_mesh(soup), NormalWeighting::kAngle, normals);
      ASSERT_EQ(scratch.normals, normals) << "the sweep's normals are left in the scratch";
      double moved = 0;
      for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
        const Vec3 d = mesh.position(VertexId(v)) - soup.positions[v];
        EXPECT_NEAR(d.dot(normals[v]), 0.0, 1e-14);
        moved = std::max(moved, d.norm());
      }
      EXPECT_GT(moved, 1e-3) << "the smoother moved the vertices";
      EXPECT_EQ(st.free_vertices, soup.positions.size());
      EXPECT_EQ(st.unknowns, (formulation == LinearFormulation::kSoft ? 1 : 2) * soup.positions.size());
      EXPECT_LT(st.energy_after, st.energy_before);
      EXPECT_LT(st.relative_residual, 1e-9);
      EXPECT_GT(st.matrix_nonzeros, st.unknowns);
    }
  }
}

TEST(LinearSmoothing, PerturbedPlanarGridStaysPlanarWithItsBoundaryFixed) {
  const TriangleSoup soup = test::jittered_grid(16, 0.3, 2);
  for (const auto formulation : {LinearFormulation::kExactLeastSquares, LinearFormulation::kSoft}) {
    for (const Smoother smoother : linear_smoothers()) {
      for (int k = 1; k <= 3; ++k) {
        Mesh mesh = test::make_mesh(soup);
        const double std_before = edge_length_stats(mesh, 0, 1e9).std_dev;
        SmoothingScratch scratch;
        const LinearSmoothingStats st = linear_smoothing(mesh, k, with(smoother), precise(formulation), scratch);
        for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
          ASSERT_EQ(mesh.position(VertexId(v)).z(), 0.0);
          if (mesh.is_boundary(VertexId(v))) {
            ASSERT_EQ(mesh.position(VertexId(v)), soup.positions[v]);
          }
        }
        EXPECT_LT(st.energy_after, st.energy_before) << "k = " << k;
        // Unlike one explicit step, the solve goes all the way to the filter's equilibrium. For k >= 2 the
        // k-rings of vertices near the fixed boundary are one-sided, and that equilibrium squeezes the rows
        // next to the boundary (on this grid k = 2 nearly doubles the edge-length spread), so evenness is
        // only a property of k = 1.
        if (k == 1) {
          EXPECT_LT(edge_length_stats(mesh, 0, 1e9).std_dev, std_before);
        }
      }
    }
  }
}

TEST(LinearSmoothing, LockedVerticesStayFixed) {
  const TriangleSoup soup = test::jittered_sphere(2, 0.05, 3);
  Mesh mesh = test::make_mesh(soup);
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); v += 7) mesh.set_vertex_flags(VertexId(v), kVertexLocked);
  SmoothingScratch scratch;
  const LinearSmoothingStats st = linear_smoothing(mesh, 2, with(Smoother::kLinearLdlt), scratch);
  std::size_t locked = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); v += 7, ++locked)
    EXPECT_EQ(mesh.position(VertexId(v)), soup.positions[v]);
  EXPECT_EQ(st.free_vertices, soup.positions.size() - locked);
}

TEST(LinearSmoothing, DirectAndIterativeSolversAgree) {
  const TriangleSoup soup = test::jittered_sphere(3, 0.03, 4);
  for (const auto formulation : {LinearFormulation::kExactLeastSquares, LinearFormulation::kSoft}) {
    auto run = [&](Smoother smoother) {
      Mesh mesh = test::make_mesh(soup);
      SmoothingScratch scratch;
      linear_smoothing(mesh, 2, with(smoother), precise(formulation), scratch);
      return positions_of(mesh);
    };
    const auto ldlt = run(Smoother::kLinearLdlt);
    for (const Smoother other : linear_smoothers()) {
      const auto p = run(other);
      for (std::size_t v = 0; v < p.size(); ++v) ASSERT_LT((p[v] - ldlt[v]).norm(), 1e-9) << "vertex " << v;
    }
  }
}

TEST(LinearSmoothing, SameResultForAnyThreadCount) {
  const TriangleSoup soup = test::jittered_grid(16, 0.3, 5);
  for (const Smoother smoother : linear_smoothers()) {
    auto run = [&](int threads) {
      Mesh mesh = test::make_mesh(soup);
      SmoothingScratch scratch;
      run_with_threads(threads, [&] { linear_smoothing(mesh, 3, with(smoother), scratch); });
      return positions_of(mesh);
    };
    const auto one = run(1);
    EXPECT_EQ(run(2), one);
    EXPECT_EQ(run(3), one);
  }
}

TEST(LinearSmoothing, LambdaScalesTheStepAndSweepsRepeatIt) {
  const TriangleSoup soup = test::jittered_sphere(2, 0.05, 6);
  auto run = [&](double lambda, int sweeps) {
    Mesh mesh = test::make_mesh(soup);
    SmoothingOptions o = with(Smoother::kLinearLdlt);
    o.lambda = lambda;
    o.sweeps = sweeps;
    SmoothingScratch scratch;
    linear_smoothing(mesh, 2, o, scratch);
    return positions_of(mesh);
  };
  const auto full = run(1.0, 1), half = run(0.5, 1), twice = run(1.0, 2);
  for (std::size_t v = 0; v < full.size(); ++v)
    EXPECT_LT((half[v] - soup.positions[v] - 0.5 * (full[v] - soup.positions[v])).norm(), 1e-15);
  EXPECT_NE(twice, full);
}

TEST(LinearSmoothing, ZeroSweepsDoNothing) {
  const TriangleSoup soup = test::jittered_grid(10, 0.3, 7);
  for (const Smoother smoother : linear_smoothers()) {
    Mesh mesh = test::make_mesh(soup);
    SmoothingOptions o = with(smoother);
    o.sweeps = 0;
    SmoothingScratch scratch;
    const LinearSmoothingStats st = linear_smoothing(mesh, 2, o, scratch);
    EXPECT_EQ(positions_of(mesh), soup.positions);
    EXPECT_EQ(st.unknowns, 0u);
    EXPECT_EQ(st.matrix_nonzeros, 0u);
  }
}

TEST(LinearSmoothing, RefusesTheExplicitFilterAndMissingSolvers) {
  Mesh mesh = test::make_mesh(test::grid(4, 4));
  SmoothingScratch scratch;
  EXPECT_THROW(linear_smoothing(mesh, 2, with(Smoother::kExplicit), scratch), InputError);
  if (!linear_smoothing_has_cholmod()) {
    EXPECT_THROW(linear_smoothing(mesh, 2, with(Smoother::kLinearCholmod), scratch), InputError);
  }
  LinearSystemOptions bad;
  bad.regularization = 0;
  EXPECT_THROW(linear_smoothing(mesh, 2, with(Smoother::kLinearLdlt), bad, scratch), InputError);
}

TEST(LinearSmoothing, TheRemesherRunsWithIt) {
  // options.smoothing.smoother reaches the iterations: the run is valid and differs from the explicit one.
  const Mesh input = test::make_mesh(test::jittered_sphere(3, 0.03, 8));
  auto run = [&](Smoother smoother) {
    RemeshOptions o;
    const double l = mean_edge_length(input);
    o.emin = 0.8 * l;
    o.emax = 1.2 * l;
    o.iterations = 3;
    o.rings = 1;
    o.smoothing.smoother = smoother;
    return remesh(input, o);
  };
  const RemeshResult linear = run(Smoother::kLinearCg);
  ASSERT_MESH_VALID(linear.mesh);
  EXPECT_EQ(linear.stats.o_final,
            edge_length_stats(linear.mesh, 0.8 * mean_edge_length(input), 1.2 * mean_edge_length(input)).bad());
  const RemeshResult explicit_run = run(Smoother::kExplicit);
  EXPECT_NE(positions_of(linear.mesh), positions_of(explicit_run.mesh));
}

}  // namespace
}  // namespace evenmesh
