#include "engine/remesh/valence.h"

#include "engine/core/parallel.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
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

/// A 16-by-16 grid whose squares take one diagonal or the other at random (valences 3 to 9), folded up by
/// 90° along x = 8, the fold marked as a crease. sides_off() counts, over the fold's interior vertices, how
/// far each side's face count is from three (the round number of 60° angles a flat side spans).
struct FoldedGrid {
  Mesh mesh;
  explicit FoldedGrid(unsigned seed) {
    TriangleSoup soup;
    const int n = 16, fold = 8;
    std::mt19937 rng(seed);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) soup.positions.push_back(i <= fold ? Vec3(i, j, 0) : Vec3(fold, j, i - fold));
    const auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
        if (rng() % 2 == 0) {
          soup.triangles.push_back({a, b, c});
          soup.triangles.push_back({a, c, d});
        } else {
          soup.triangles.push_back({a, b, d});
          soup.triangles.push_back({b, c, d});
        }
      }
    mesh = test::make_mesh(soup);
    const auto on_fold = [&](VertexId v) { return mesh.position(v).x() == fold && mesh.position(v).z() == 0; };
    for (std::uint32_t h = 0; h < mesh.halfedge_capacity(); ++h) {
      const HalfedgeId he(h);
      if (on_fold(mesh.from_vertex(he)) && on_fold(mesh.to_vertex(he))) mesh.set_edge_flags(he, kEdgeFeature);
    }
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
      if (on_fold(VertexId(v))) mesh.set_vertex_flags(VertexId(v), kVertexFeature);
  }

  [[nodiscard]] int sides_off() const {
    int off = 0;
    for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi) {
      const VertexId v(vi);
      if (!(mesh.vertex_flags(v) & kVertexFeature) || mesh.is_boundary(v)) continue;
      int faces[2] = {0, 0};  // on the flat side (z = 0), on the raised one
      mesh.for_each_outgoing(v, [&](HalfedgeId h) {
        const double z = mesh.position(mesh.to_vertex(h)).z() + mesh.position(mesh.to_vertex(Mesh::next(h))).z();
        ++faces[z > 0 ? 1 : 0];
      });
      off += std::abs(faces[0] - 3) + std::abs(faces[1] - 3);
    }
    return off;
  }
};

TEST(Valence, ACreaseVertexWantsThreeFacesOnEachFlatSide) {
  // Judged by its valence alone, a fold vertex with four faces on one side and two on the other is as good
  // as one with three and three, and the flips leave many sides unbalanced; judged side by side, fewer.
  // Nothing flips across the crease either way.
  int off[2] = {0, 0};  // total rule, side by side
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (int sectors = 0; sectors < 2; ++sectors) {
      FoldedGrid g(seed);
      ValenceOptions options;
      options.sector_targets = sectors == 1;
      EXPECT_GT(correct_valence(g.mesh, options).flips, 0u);
      EXPECT_MESH_VALID(g.mesh);
      for (std::uint32_t h = 0; h < g.mesh.halfedge_capacity(); ++h) {
        const HalfedgeId he(h);
        if (g.mesh.halfedge_flags(he) & kEdgeFeature) {
          EXPECT_EQ(g.mesh.position(g.mesh.from_vertex(he)).x(), 8.0) << "a crease edge was flipped";
        }
      }
      off[sectors] += g.sides_off();
    }
  EXPECT_GT(off[0], 0) << "the configuration should need the side-by-side rule";
  EXPECT_LT(10 * off[1], 7 * off[0]) << off[1] << " sides off by one face, against " << off[0];
}

TEST(Valence, SmoothMeshesFlipAlikeWithOrWithoutSides) {
  // The side-by-side rule only concerns feature vertices: without any, the flips are the same.
  TriangleSoup soup = test::grid(14, 14, 1.0, true);
  for (auto& p : soup.positions) p.z() = 0.05 * std::sin(p.x()) * std::cos(p.y());
  std::vector<std::vector<std::uint32_t>> corners;
  for (bool sectors : {false, true}) {
    Mesh mesh = test::make_mesh(soup);
    ValenceOptions options;
    options.sector_targets = sectors;
    correct_valence(mesh, options);
    corners.emplace_back(mesh.corner_vertices().begin(), mesh.corner_vertices().end());
  }
  EXPECT_EQ(corners[0], corners[1]);
}

}  // namespace
}  // namespace evenmesh
