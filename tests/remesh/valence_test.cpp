#include "engine/remesh/valence.h"

#include "engine/core/parallel.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace evenmesh {
namespace {

int deviation(const Mesh& mesh) {
  int sum = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    const int d = mesh.valence(VertexId(v)) - (mesh.is_boundary(VertexId(v)) ? 4 : 6);
    sum += d * d;
  }
  return sum;
}

TEST(Valence, AFlipThatLowersTheDeviationIsMade) {
  // Two triangles (0, 1, 2), (1, 0, 3) inside a ring where 0 and 1 have high valence and 2, 3 low:
  // the alternating grid has interior valences 4 and 8, the regular lattice all 6.
  Mesh mesh = test::make_mesh(test::grid(8, 8, 1.0, /*alternate=*/true));
  const int before = deviation(mesh);
  const ValencePassStats s = correct_valence(mesh, {});
  EXPECT_MESH_VALID(mesh);
  EXPECT_GT(s.flips, 0u);
  EXPECT_LT(deviation(mesh), before);
  int regular = 0, interior = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    if (mesh.is_boundary(VertexId(v))) continue;
    ++interior;
    regular += mesh.valence(VertexId(v)) == 6;
  }
  EXPECT_GT(regular, interior * 3 / 4);
}

TEST(Valence, RegularLatticeIsLeftAlone) {
  Mesh mesh = test::make_mesh(test::grid(6, 6));
  const auto corners = std::vector<std::uint32_t>(mesh.corner_vertices().begin(), mesh.corner_vertices().end());
  EXPECT_EQ(correct_valence(mesh, {}).flips, 0u);
  EXPECT_TRUE(std::equal(corners.begin(), corners.end(), mesh.corner_vertices().begin()));
}

int folded_faces(const Mesh& mesh) {
  int folded = 0;
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    const Vec3 a = mesh.position(mesh.face_vertex(FaceId(f), 0)), b = mesh.position(mesh.face_vertex(FaceId(f), 1)),
               c = mesh.position(mesh.face_vertex(FaceId(f), 2));
    folded += (b - a).cross(c - a).z() <= 0;
  }
  return folded;
}

TEST(Valence, GuardedFlipsNeverFoldAFace) {
  // The alternating grid wants many flips; with strong in-plane jitter some of them would fold a face over.
  TriangleSoup soup = test::grid(16, 16, 1.0, true);
  std::mt19937 rng(7);  // a seed whose jitter leaves the input unfolded but makes one unguarded flip fold
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  for (auto& p : soup.positions)
    if (p.x() > 0 && p.x() < 16 && p.y() > 0 && p.y() < 16) p += Vec3(u(rng), u(rng), 0);
  ASSERT_EQ(folded_faces(test::make_mesh(soup)), 0);
  for (bool guard : {true, false}) {
    Mesh mesh = test::make_mesh(soup);
    ValenceOptions options;
    options.geometric_guard = guard;
    if (!guard) options.max_turn_deg = 180;  // the fold guard would refuse those flips too
    EXPECT_GT(correct_valence(mesh, options).flips, 50u);
    EXPECT_MESH_VALID(mesh);
    if (guard) {
      EXPECT_EQ(folded_faces(mesh), 0);
    } else {
      EXPECT_GT(folded_faces(mesh), 0) << "the configuration should need the guard";
    }
  }
}

TEST(Valence, SameResultForAnyThreadCount) {
  TriangleSoup soup = test::grid(20, 20, 1.0, true);
  for (auto& p : soup.positions) p.z() = 0.05 * std::sin(p.x()) * std::cos(p.y());
  auto run = [&](int threads) {
    Mesh mesh = test::make_mesh(soup);
    run_with_threads(threads, [&] { correct_valence(mesh, {}); });
    return std::vector<std::uint32_t>(mesh.corner_vertices().begin(), mesh.corner_vertices().end());
  };
  const auto one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);
}

}  // namespace
}  // namespace evenmesh
