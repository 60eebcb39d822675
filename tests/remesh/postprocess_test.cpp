#include "engine/remesh/postprocess.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

namespace evenmesh {
namespace {

using post_detail::CgWorkspace;
using post_detail::Region;
using test::jittered_sphere_mesh;
using test::make_mesh;
using test::SphereJitter;

// The grid sheared into the equilateral lattice: every edge has length h.
Mesh lattice(int n, double h = 1.0) {
  TriangleSoup soup = test::grid(n, n, h);
  for (Vec3& p : soup.positions) p = Vec3(p.x() - 0.5 * p.y(), p.y() * std::sqrt(3.0) / 2, 0.0);
  return make_mesh(soup);
}

void jitter_interior(Mesh& mesh, double amplitude, unsigned seed, bool planar) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    if (mesh.is_boundary(VertexId(v))) continue;
    const Vec3 d(u(rng), u(rng), planar ? 0.0 : u(rng));
    mesh.position(VertexId(v)) += d;
  }
}

std::size_t bad_count(const Mesh& mesh, double emin, double emax) { return edge_length_stats(mesh, emin, emax).bad(); }

using test::same_mesh;

// S = star minus boundary, R = N(S) \ S, as the pass builds them.
void region_sets(const Mesh& mesh, HalfedgeId h, int rings, std::vector<std::uint32_t>& free,
                 std::vector<std::uint32_t>& fixed) {
  NeighborhoodCollector nc;
  free.clear();
  fixed.clear();
  for (const auto& e : nc.edge_star(mesh, h, rings))
    if (!mesh.is_boundary(e.vertex)) free.push_back(e.vertex.idx());
  for (auto v : free)
    mesh.for_each_neighbor(VertexId(v), [&](VertexId u) {
      if (std::find(free.begin(), free.end(), u.idx()) == free.end() &&
          std::find(fixed.begin(), fixed.end(), u.idx()) == fixed.end())
        fixed.push_back(u.idx());
    });
}

// ---- energy, gradient, line search ----------------------------------------------------------------------------

class RegionMath : public ::testing::TestWithParam<PostPassKind> {};

TEST_P(RegionMath, EnergyMatchesDefinitionAndGradientMatchesFiniteDifferences) {
  const PostPassKind kind = GetParam();
  Mesh mesh = lattice(8);
  jitter_interior(mesh, 0.2, 7, false);  // out of plane too, so the tangent frames vary
  const double m = 1.05;
  const HalfedgeId h = mesh.find_halfedge(VertexId(4 * 9 + 4), VertexId(4 * 9 + 5));
  ASSERT_TRUE(h.valid());
  std::vector<std::uint32_t> free, fixed;
  region_sets(mesh, h, 2, free, fixed);
  std::vector<Vec3> normals;
  compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
  std::vector<std::uint32_t> local(mesh.vertex_capacity(), kInvalidIndex);
  Region region;
  post_detail::build_region(mesh, free, fixed, kind, normals, m, region, local);
  EXPECT_TRUE(std::all_of(local.begin(), local.end(), [](auto x) { return x == kInvalidIndex; }));
  ASSERT_EQ(region.unknowns(), free.size() * (kind == PostPassKind::kTangent ? 2u : 3u));

  // E1 literally: ordered pairs i ∈ S, j ∈ N(i).
  double e_def = 0;
  for (auto v : free)
    mesh.for_each_neighbor(VertexId(v), [&](VertexId u) {
      const double g = (mesh.position(VertexId(v)) - mesh.position(u)).squaredNorm() - m * m;
      e_def += g * g;
    });
  std::vector<Vec3> scratch;
  const double e0 = post_detail::region_energy(region, region.position, {}, scratch);
  EXPECT_NEAR(e0, e_def, 1e-12 * e_def);

  // Gradient at a random displaced configuration against central differences.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Vec3> pos = region.position;
  for (std::uint32_t a = 0; a < region.free; ++a)
    for (int k = 0; k < region.dof; ++k) pos[a] += u(rng) * region.basis[3 * a + k];
  std::vector<double> grad(region.unknowns());
  post_detail::region_energy(region, pos, grad, scratch);
  const double step = 1e-6;
  double max_err = 0, max_g = 0;
  for (std::uint32_t a = 0; a < region.free; ++a)
    for (int k = 0; k < region.dof; ++k) {
      std::vector<Vec3> p1 = pos, p2 = pos;
      p1[a] += step * region.basis[3 * a + k];
      p2[a] -= step * region.basis[3 * a + k];
      const double fd =
          (post_detail::region_energy(region, p1, {}, scratch) - post_detail::region_energy(region, p2, {}, scratch)) /
          (2 * step);
      max_err = std::max(max_err, std::abs(fd - grad[std::size_t(a) * region.dof + k]));
      max_g = std::max(max_g, std::abs(fd));
    }
  EXPECT_GT(max_g, 1e-3);
  EXPECT_LT(max_err, 1e-6 * (1 + max_g));

  // The tangent basis is orthonormal and orthogonal to the normal.
  if (kind == PostPassKind::kTangent)
    for (std::uint32_t a = 0; a < region.free; ++a) {
      const Vec3& n = normals[free[a]];
      const Vec3 &t1 = region.basis[3 * a], &t2 = region.basis[3 * a + 1];
      EXPECT_NEAR(t1.norm(), 1, 1e-14);
      EXPECT_NEAR(t2.norm(), 1, 1e-14);
      EXPECT_NEAR(t1.dot(t2), 0, 1e-14);
      EXPECT_NEAR(t1.dot(n), 0, 1e-14);
      EXPECT_NEAR(t2.dot(n), 0, 1e-14);
    }

  // The quartic along a line is the energy along that line, and its argmin is the global one (dense sampling).
  std::vector<Vec3> dir(pos.size(), Vec3::Zero());
  for (std::uint32_t a = 0; a < region.free; ++a)
    for (int k = 0; k < region.dof; ++k) dir[a] += u(rng) * 3 * region.basis[3 * a + k];
  const auto c = post_detail::line_quartic(region, pos, dir);
  const auto energy_at = [&](double t) {
    std::vector<Vec3> p = pos;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += t * dir[i];
    return post_detail::region_energy(region, p, {}, scratch);
  };
  for (double t : {0.0, 0.3, -0.7, 1.9}) {
    const double poly = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
    EXPECT_NEAR(poly, energy_at(t), 1e-9 * (1 + energy_at(t))) << "t = " << t;
  }
  const double t_star = post_detail::quartic_argmin(c);
  const double e_star = energy_at(t_star);
  double e_min_sampled = energy_at(0);
  for (int i = 1; i <= 20000; ++i) e_min_sampled = std::min(e_min_sampled, energy_at(4.0 * i / 20000));
  EXPECT_LE(e_star, e_min_sampled + 1e-9 * (1 + e_min_sampled));
}

INSTANTIATE_TEST_SUITE_P(Kinds, RegionMath, ::testing::Values(PostPassKind::kTangent, PostPassKind::kFree),
                         [](const auto& param_info) {
                           return param_info.param == PostPassKind::kTangent ? "Tangent" : "Free";
                         });

double quartic(const std::array<double, 5>& c, double t) {
  return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
}

TEST(QuarticLineSearch, GlobalMinimumVersusDenseSampling) {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0, 1);
  std::uniform_int_distribution<int> nterms(1, 6);
  for (int trial = 0; trial < 500; ++trial) {
    // A sum of squares of quadratics, like the energy along a line.
    std::array<double, 5> c{0, 0, 0, 0, 0};
    for (int k = nterms(rng); k > 0; --k) {
      const double q0 = nd(rng), q1 = nd(rng), q2 = nd(rng), w = 1 + std::abs(nd(rng));
      c[0] += w * q0 * q0;
      c[1] += 2 * w * q0 * q1;
      c[2] += w * (q1 * q1 + 2 * q0 * q2);
      c[3] += 2 * w * q1 * q2;
      c[4] += w * q2 * q2;
    }
    const double t = post_detail::quartic_argmin(c);
    ASSERT_TRUE(std::isfinite(t));
    ASSERT_GE(t, 0);
    // Search range: beyond the Fujiwara bound every sample is higher anyway; 50 covers these coefficients.
    double best = quartic(c, 0);
    double best_t = 0;
    for (int i = 1; i <= 100000; ++i) {
      const double s = 50.0 * i / 100000;
      if (quartic(c, s) < best) best = quartic(c, s), best_t = s;
    }
    EXPECT_LE(quartic(c, t), best + 1e-10 * (1 + std::abs(best)))
        << "trial " << trial << " t " << t << " vs " << best_t;
    if (t > 0) {
      const double d1 = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * 4 * c[4]));
      EXPECT_LT(std::abs(d1), 1e-8 * (1 + std::abs(c[1]) + std::abs(c[2]) + std::abs(c[3]) + std::abs(c[4])));
    }
  }
}

TEST(QuarticLineSearch, PicksTheLowerOfTwoWells) {
  // E(t) = ((t-1)(t-3))² + s·t: two wells at ~1 and ~3; the tilt decides which is global.
  const auto make = [](double s) {
    // (t² - 4t + 3)² = t⁴ - 8t³ + 22t² - 24t + 9
    return std::array<double, 5>{9, -24 + s, 22, -8, 1};
  };
  EXPECT_NEAR(post_detail::quartic_argmin(make(0.1)), 1.0, 0.05);
  EXPECT_NEAR(post_detail::quartic_argmin(make(-0.1)), 3.0, 0.05);
  // Increasing at 0 with a deeper well later: still found.
  const std::array<double, 5> late{9, 1, 22 - 24 - 2, -8, 1};  // E'(0) > 0
  const double t = post_detail::quartic_argmin(late);
  double best = 1e300;
  for (int i = 0; i <= 100000; ++i) best = std::min(best, quartic(late, 10.0 * i / 100000));
  EXPECT_GT(t, 0);
  EXPECT_LE(quartic(late, t), best + 1e-9);
  // Non-descent monotone quartic: t = 0. Constant line: t = 0. Quadratic fallback.
  EXPECT_EQ(post_detail::quartic_argmin({1, 1, 1, 0, 1}), 0.0);
  EXPECT_EQ(post_detail::quartic_argmin({1, 0, 0, 0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(post_detail::quartic_argmin({1, -2, 1, 0, 0}), 1.0);
  EXPECT_EQ(post_detail::quartic_argmin({1, -2, 1, -1, 0}), 0.0);  // unbounded cubic: refuse
  EXPECT_EQ(post_detail::quartic_argmin({1, std::nan(""), 1, 0, 1}), 0.0);
  // Scale invariance: the same quartic in t' = 1e6·t.
  const std::array<double, 5> wide{9, (-24 + 0.1) * 1e-6, 22e-12, -8e-18, 1e-24};
  EXPECT_NEAR(post_detail::quartic_argmin(wide), 1e6, 5e4);
}

TEST(RegionSolve, CgLowersEnergyMonotonicallyAndReachesStationarity) {
  Mesh mesh = lattice(10);
  jitter_interior(mesh, 0.25, 5, true);
  const HalfedgeId h = mesh.find_halfedge(VertexId(5 * 11 + 5), VertexId(5 * 11 + 6));
  std::vector<std::uint32_t> free, fixed;
  region_sets(mesh, h, 3, free, fixed);
  std::vector<std::uint32_t> local(mesh.vertex_capacity(), kInvalidIndex);
  for (auto variant : {CgVariant::kPolakRibierePlus, CgVariant::kFletcherReeves}) {
    Region region;
    post_detail::build_region(mesh, free, fixed, PostPassKind::kFree, {}, 1.0, region, local);
    CgWorkspace work;
    const auto res = post_detail::minimize_region(region, variant, 2000, work);
    EXPECT_LT(res.e_end, 0.5 * res.e_start);
    EXPECT_GT(res.iterations, 0u);
    std::vector<double> grad(region.unknowns());
    std::vector<Vec3> scratch;
    const double e = post_detail::region_energy(region, work.pos, grad, scratch);
    EXPECT_EQ(e, res.e_end);
    double gn = 0;
    for (double g : grad) gn += g * g;
    EXPECT_LT(std::sqrt(gn), 1e-4 * (1 + e)) << "variant " << int(variant);
    // Fewer iterations give a higher (or equal) energy, never a higher than the start.
    CgWorkspace w2;
    const auto few = post_detail::minimize_region(region, variant, 3, w2);
    EXPECT_LE(few.iterations, 3u);
    EXPECT_LT(few.e_end, few.e_start);
    EXPECT_GE(few.e_end, res.e_end);
    // A looser relative tolerance stops earlier, with the gradient below that fraction of its start.
    CgWorkspace w3;
    const auto loose = post_detail::minimize_region(region, variant, 2000, w3, 1e-2);
    EXPECT_LT(loose.iterations, res.iterations);
    EXPECT_LT(loose.e_end, loose.e_start);
    std::vector<double> g0(region.unknowns()), g1(region.unknowns());
    post_detail::region_energy(region, region.position, g0, scratch);
    post_detail::region_energy(region, w3.pos, g1, scratch);
    double n0 = 0, n1 = 0;
    for (std::size_t k = 0; k < g0.size(); ++k) {
      n0 += g0[k] * g0[k];
      n1 += g1[k] * g1[k];
    }
    EXPECT_LE(std::sqrt(n1), 1e-2 * std::sqrt(n0)) << "variant " << int(variant);
  }
}

// ---- whole passes ------------------------------------------------------------------------------------------------

TEST(PostProcess, PlanarLatticeBothPassesLowerEnergyAndBadCount) {
  const double emin = 0.8, emax = 1.2, m = 1.0;
  for (PostPassKind kind : {PostPassKind::kTangent, PostPassKind::kFree}) {
    Mesh mesh = lattice(20);
    jitter_interior(mesh, 0.17, 21, true);
    const Mesh before = mesh;
    const std::size_t bad0 = bad_count(mesh, emin, emax);
    ASSERT_GT(bad0, 10u);
    const double e0 = edge_length_energy(mesh, m);
    const PostProcessStats st = postprocess_pass(mesh, kind, emin, emax, PostProcessOptions{});
    EXPECT_EQ(st.bad_before, bad0);
    EXPECT_EQ(st.listed_edges, bad0);
    EXPECT_EQ(st.bad_after, bad_count(mesh, emin, emax));
    EXPECT_LT(st.bad_after, bad0 / 4) << "kind " << int(kind);
    EXPECT_GT(st.solved_regions, 0u);
    EXPECT_LE(st.solved_regions, st.listed_edges);
    EXPECT_GT(st.cg_iterations, 0u);
    EXPECT_LT(edge_length_energy(mesh, m), 0.5 * e0);
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
      const VertexId id(v);
      EXPECT_LE(std::abs(mesh.position(id).z()), 1e-12);
      if (mesh.is_boundary(id)) {
        EXPECT_EQ(mesh.position(id), before.position(id)) << "boundary vertex " << v;
      }
      EXPECT_TRUE(mesh.position(id).allFinite());
    }
    EXPECT_MESH_VALID(mesh);
    EXPECT_EQ(mesh.corner_vertices().size(), before.corner_vertices().size());
    EXPECT_TRUE(
        std::equal(mesh.corner_vertices().begin(), mesh.corner_vertices().end(), before.corner_vertices().begin()));
  }
}

TEST(PostProcess, TangentPassKeepsVerticesInTheirTangentPlanes) {
  // On a curved surface every vertex moves within the plane through its position orthogonal to its
  // pass-start normal.
  Mesh mesh = jittered_sphere_mesh(3, 0.12, 4, SphereJitter::kUnitMeanEdge);
  std::vector<Vec3> normals;
  compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
  const Mesh before = mesh;
  const auto st = postprocess_pass(mesh, PostPassKind::kTangent, 0.8, 1.2, PostProcessOptions{});
  EXPECT_GT(st.solved_regions, 0u);
  std::size_t moved = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    const Vec3 d = mesh.position(VertexId(v)) - before.position(VertexId(v));
    moved += d.norm() > 0;
    EXPECT_LE(std::abs(d.dot(normals[v])), 1e-12 * (1 + d.norm()));
  }
  EXPECT_GT(moved, 10u);
}

TEST(PostProcess, JitteredSphereBothPassesReduceBadEdges) {
  Mesh mesh = jittered_sphere_mesh(3, 0.15, 9, SphereJitter::kUnitMeanEdge);
  const double emin = 0.8, emax = 1.2;
  const std::size_t bad0 = bad_count(mesh, emin, emax);
  ASSERT_GT(bad0, 20u);
  const double e0 = edge_length_energy(mesh, 1.0);
  PostProcessOptions options;
  options.free_passes = 1;  // the paper's free pass (off in the remesher's default)
  const PostProcessResult r = postprocess(mesh, emin, emax, options);
  EXPECT_EQ(r.constrained.bad_before, bad0);
  EXPECT_LT(r.constrained.bad_after, bad0);
  EXPECT_EQ(r.free.bad_before, r.constrained.bad_after);
  EXPECT_LT(r.free.bad_after, r.free.bad_before);
  EXPECT_EQ(r.free.bad_after, bad_count(mesh, emin, emax));
  EXPECT_LT(edge_length_energy(mesh, 1.0), e0);
  EXPECT_MESH_VALID(mesh);
}

TEST(PostProcess, ResultDoesNotDependOnTheUnitOfLength) {
  // The same mesh and interval in units 10^4 times smaller (a scan in metres with sub-millimetre edges):
  // the energy scales with length^4, so a solver with an absolute convergence test would stop at once.
  Mesh unit = jittered_sphere_mesh(3, 0.15, 9, SphereJitter::kUnitMeanEdge);
  Mesh small = unit;
  constexpr double kScale = 1e-4;
  for (std::uint32_t v = 0; v < small.vertex_capacity(); ++v) small.position(VertexId(v)) *= kScale;
  const PostProcessStats a = postprocess_pass(unit, PostPassKind::kTangent, 0.8, 1.2, PostProcessOptions{});
  const PostProcessStats b =
      postprocess_pass(small, PostPassKind::kTangent, 0.8 * kScale, 1.2 * kScale, PostProcessOptions{});
  ASSERT_LT(a.bad_after, a.bad_before);
  EXPECT_EQ(b.bad_before, a.bad_before);
  EXPECT_EQ(b.bad_after, a.bad_after);
}

TEST(PostProcess, TwoPassesOfEachKindAccumulate) {
  Mesh mesh = jittered_sphere_mesh(3, 0.15, 9, SphereJitter::kUnitMeanEdge);
  PostProcessOptions o;
  o.constrained_passes = 2;
  o.free_passes = 2;
  const PostProcessResult r = postprocess(mesh, 0.8, 1.2, o);
  Mesh single = jittered_sphere_mesh(3, 0.15, 9, SphereJitter::kUnitMeanEdge);
  const auto first = postprocess_pass(single, PostPassKind::kTangent, 0.8, 1.2, o);
  EXPECT_EQ(r.constrained.bad_before, first.bad_before);
  EXPECT_GE(r.constrained.listed_edges, first.listed_edges);
  EXPECT_LE(r.constrained.bad_after, first.bad_after);
  EXPECT_EQ(r.free.bad_after, bad_count(mesh, 0.8, 1.2));
  // Disabled: nothing moves.
  Mesh untouched = jittered_sphere_mesh(3, 0.15, 9, SphereJitter::kUnitMeanEdge);
  const Mesh copy = untouched;
  o.enabled = false;
  const PostProcessResult none = postprocess(untouched, 0.8, 1.2, o);
  EXPECT_TRUE(same_mesh(untouched, copy));
  EXPECT_EQ(none.constrained.bad_before, none.free.bad_after);
  EXPECT_EQ(none.free.solved_regions, 0u);
}

// A test-side serial reference: the list processed strictly in order, one region after the other.
void serial_reference_pass(Mesh& mesh, PostPassKind kind, double emin, double emax, const PostProcessOptions& o) {
  const auto bad = out_of_interval_edges(mesh, emin, emax);
  std::vector<Vec3> normals;
  if (kind == PostPassKind::kTangent) compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
  const auto is_bad = [&](double len) { return len < emin || len > emax; };
  struct Item {
    std::uint32_t priority = 0;
    std::vector<std::uint32_t> free, fixed;
  };
  std::vector<Item> items(bad.size());
  NeighborhoodCollector nc;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    std::vector<std::uint32_t> star;
    for (const auto& e : nc.edge_star(mesh, bad[i], o.star_rings)) star.push_back(e.vertex.idx());
    const auto in_star = [&](VertexId u) { return std::find(star.begin(), star.end(), u.idx()) != star.end(); };
    for (auto v : star)
      mesh.for_each_neighbor(VertexId(v), [&](VertexId u) {
        if (is_bad((mesh.position(u) - mesh.position(VertexId(v))).norm()) && (!in_star(u) || v < u.idx()))
          ++items[i].priority;
      });
    for (auto v : star) {
      const VertexId id(v);
      const bool fixed = mesh.is_boundary(id) || (mesh.vertex_flags(id) & kVertexLocked) ||
                         (kind == PostPassKind::kTangent && normals[v] == Vec3::Zero());
      if (!fixed) items[i].free.push_back(v);
    }
    for (auto v : items[i].free)
      mesh.for_each_neighbor(VertexId(v), [&](VertexId u) {
        auto& f = items[i].fixed;
        if (std::find(items[i].free.begin(), items[i].free.end(), u.idx()) == items[i].free.end() &&
            std::find(f.begin(), f.end(), u.idx()) == f.end())
          f.push_back(u.idx());
      });
  }
  std::vector<std::size_t> order(bad.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return items[a].priority > items[b].priority; });
  std::vector<std::uint32_t> local(mesh.vertex_capacity(), kInvalidIndex);
  Region region;
  CgWorkspace work;
  for (auto i : order) {
    if (items[i].free.empty()) continue;
    if (o.skip_good_edges && !is_bad(edge_length(mesh, bad[i]))) continue;
    post_detail::build_region(mesh, items[i].free, items[i].fixed, kind, normals, 0.5 * (emin + emax), region, local);
    const auto res = post_detail::minimize_region(region, o.cg, o.max_cg_iterations, work);
    if (res.e_end < res.e_start)
      for (std::size_t a = 0; a < items[i].free.size(); ++a) mesh.position(VertexId(items[i].free[a])) = work.pos[a];
  }
}

TEST(PostProcess, ParallelEqualsSerialBitwise) {
  const double emin = 0.8, emax = 1.2;
  // 2562 vertices, many overlapping regions.
  const Mesh start = jittered_sphere_mesh(4, 0.15, 17, SphereJitter::kUnitMeanEdge);
  ASSERT_GT(bad_count(start, emin, emax), 200u);
  for (const bool guard : {false, true})
    for (PostPassKind kind : {PostPassKind::kTangent, PostPassKind::kFree}) {
      // The serial reference below has no fold guard; with it, the schedule must still not matter.
      PostProcessOptions o;
      o.fold_guard = guard;
      std::vector<Mesh> results;
      std::vector<PostProcessStats> stats;
      for (int threads : {1, 2, 3}) {
        Mesh mesh = start;
        stats.push_back(run_with_threads(threads, [&] { return postprocess_pass(mesh, kind, emin, emax, o); }));
        results.push_back(std::move(mesh));
      }
      // Windows of the priority list (set up and coloured one at a time) give the same result for any size,
      // down to one region per window (the serial order itself).
      for (std::size_t window : {1, 7, 100}) {
        PostProcessOptions w = o;
        w.region_window = window;
        Mesh mesh = start;
        stats.push_back(run_with_threads(2, [&] { return postprocess_pass(mesh, kind, emin, emax, w); }));
        results.push_back(std::move(mesh));
      }
      Mesh reference = start;
      serial_reference_pass(reference, kind, emin, emax, o);
      for (std::size_t i = 0; i < results.size(); ++i) {
        EXPECT_TRUE(same_mesh(results[i], results[0])) << "run " << i << " (threads 1, 2, 3; windows 1, 7, 100)";
        EXPECT_EQ(stats[i].solved_regions, stats[0].solved_regions);
        EXPECT_EQ(stats[i].cg_iterations, stats[0].cg_iterations);
        EXPECT_EQ(stats[i].bad_after, stats[0].bad_after);
      }
      if (!guard) {
        EXPECT_TRUE(same_mesh(results[0], reference)) << "the coloured schedule must reproduce the list order";
      }
      EXPECT_FALSE(same_mesh(results[0], start));
    }
}

TEST(PostProcess, AlternativeOptionsAreDeterministicAndEffective) {
  const double emin = 0.8, emax = 1.2;
  const Mesh start = jittered_sphere_mesh(3, 0.15, 23, SphereJitter::kUnitMeanEdge);
  const std::size_t bad0 = bad_count(start, emin, emax);
  PostProcessOptions o;
  o.star = EdgeStarMode::kEndpointDistance;
  o.priority = PostPriority::kInside;
  o.cg = CgVariant::kFletcherReeves;
  o.star_rings = 3;
  Mesh a = start, b = start;
  const auto sa = run_with_threads(1, [&] { return postprocess_pass(a, PostPassKind::kFree, emin, emax, o); });
  const auto sb = run_with_threads(3, [&] { return postprocess_pass(b, PostPassKind::kFree, emin, emax, o); });
  EXPECT_TRUE(same_mesh(a, b));
  EXPECT_EQ(sa.cg_iterations, sb.cg_iterations);
  EXPECT_LT(sa.bad_after, bad0);
  // star_rings = 1 with the endpoint-distance star: the two endpoints and their neighbours.
  o.star_rings = 1;
  Mesh c = start;
  EXPECT_LT(postprocess_pass(c, PostPassKind::kFree, emin, emax, o).bad_after, bad0);
}

TEST(PostProcess, SkipGoodEdges) {
  // One displaced vertex makes several of its edges bad; the first region solved fixes them all.
  const double emin = 0.8, emax = 1.2;
  Mesh start = lattice(12);
  const VertexId v(6 * 13 + 6);
  start.position(v) += Vec3(0.35, 0.1, 0);
  const std::size_t bad0 = bad_count(start, emin, emax);
  ASSERT_GE(bad0, 3u);
  PostProcessOptions o;
  Mesh skip = start, noskip = start;
  const auto s1 = postprocess_pass(skip, PostPassKind::kFree, emin, emax, o);
  o.skip_good_edges = false;
  const auto s2 = postprocess_pass(noskip, PostPassKind::kFree, emin, emax, o);
  EXPECT_EQ(s1.listed_edges, bad0);
  EXPECT_EQ(s2.listed_edges, bad0);
  EXPECT_EQ(s1.bad_after, 0u);
  EXPECT_EQ(s2.bad_after, 0u);
  EXPECT_EQ(s1.solved_regions, 1u);
  EXPECT_EQ(s2.solved_regions, bad0);
  EXPECT_GT(s2.cg_iterations, s1.cg_iterations);
}

TEST(PostProcess, LockedVerticesStayPut) {
  const double emin = 0.8, emax = 1.2;
  Mesh mesh = jittered_sphere_mesh(3, 0.15, 31, SphereJitter::kUnitMeanEdge);
  const Mesh before = mesh;
  // Lock every endpoint of every third bad edge, and every 5th vertex.
  std::vector<bool> locked(mesh.vertex_capacity(), false);
  const auto bad = out_of_interval_edges(mesh, emin, emax);
  for (std::size_t i = 0; i < bad.size(); i += 3) {
    locked[mesh.from_vertex(bad[i]).idx()] = true;
    locked[mesh.to_vertex(bad[i]).idx()] = true;
  }
  for (std::uint32_t i = 0; i < mesh.vertex_capacity(); i += 5) locked[i] = true;
  for (std::uint32_t i = 0; i < mesh.vertex_capacity(); ++i)
    if (locked[i]) mesh.set_vertex_flags(VertexId(i), kVertexLocked);
  const auto r = postprocess(mesh, emin, emax, PostProcessOptions{});
  EXPECT_GT(r.constrained.solved_regions + r.free.solved_regions, 0u);
  std::size_t moved = 0;
  for (std::uint32_t i = 0; i < mesh.vertex_capacity(); ++i) {
    const bool same = mesh.position(VertexId(i)) == before.position(VertexId(i));
    if (locked[i]) {
      EXPECT_TRUE(same) << "locked vertex " << i << " moved";
    }
    moved += !same;
    EXPECT_EQ(mesh.vertex_flags(VertexId(i)), locked[i] ? kVertexLocked : 0);
  }
  EXPECT_GT(moved, 10u);
}

TEST(PostProcess, EmptyRegionsAreSkippedAndArgumentsChecked) {
  Mesh mesh = jittered_sphere_mesh(2, 0.15, 3, SphereJitter::kUnitMeanEdge);
  for (std::uint32_t i = 0; i < mesh.vertex_capacity(); ++i) mesh.set_vertex_flags(VertexId(i), kVertexLocked);
  const Mesh before = mesh;
  const auto st = postprocess_pass(mesh, PostPassKind::kFree, 0.8, 1.2, PostProcessOptions{});
  EXPECT_GT(st.listed_edges, 0u);
  EXPECT_EQ(st.solved_regions, 0u);
  EXPECT_EQ(st.bad_after, st.bad_before);
  EXPECT_TRUE(same_mesh(mesh, before));

  PostProcessOptions o;
  EXPECT_THROW(postprocess_pass(mesh, PostPassKind::kFree, 0, 1, o), InputError);
  EXPECT_THROW(postprocess_pass(mesh, PostPassKind::kFree, 1.2, 0.8, o), InputError);
  EXPECT_THROW(postprocess_pass(mesh, PostPassKind::kFree, 0.8, std::nan(""), o), InputError);
  o.star_rings = 0;
  EXPECT_THROW(postprocess_pass(mesh, PostPassKind::kFree, 0.8, 1.2, o), InputError);
  o.star_rings = 4;
  o.max_cg_iterations = -1;
  EXPECT_THROW(postprocess_pass(mesh, PostPassKind::kFree, 0.8, 1.2, o), InputError);
  // A mesh without bad edges: nothing to do.
  Mesh good = lattice(5);
  const auto none = postprocess_pass(good, PostPassKind::kTangent, 0.8, 1.2, PostProcessOptions{});
  EXPECT_EQ(none.listed_edges, 0u);
  EXPECT_EQ(none.bad_after, 0u);
}

// Timing on ~100k faces with a few hundred bad edges (prints, asserts nothing). Run explicitly with
// --gtest_also_run_disabled_tests --gtest_filter='*Timing*'.
void time_passes(const char* name, const Mesh& start, double emin, double emax) {
  std::printf("%s: %u faces, %zu bad edges\n", name, start.num_faces(), bad_count(start, emin, emax));
  for (int threads : {1, 2}) {
    for (PostPassKind kind : {PostPassKind::kTangent, PostPassKind::kFree}) {
      Mesh m = start;
      const auto t0 = std::chrono::steady_clock::now();
      const auto st = run_with_threads(threads, [&] { return postprocess_pass(m, kind, emin, emax, {}); });
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("  threads %d %s pass: %.3f s, listed %zu solved %zu cg %zu bad %zu -> %zu\n", threads,
                  kind == PostPassKind::kTangent ? "tangent" : "free", s, st.listed_edges, st.solved_regions,
                  st.cg_iterations, st.bad_before, st.bad_after);
    }
  }
}

TEST(PostProcess, DISABLED_TimingLargeMesh) {
  {
    Mesh mesh = make_mesh(test::icosphere(6, 1.0));  // 40962 vertices, 81920 faces
    const double scale = 1.0 / mean_edge_length(mesh);
    for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) mesh.position(VertexId(v)) *= scale;
    std::mt19937 rng(1);
    std::uniform_int_distribution<std::uint32_t> pick(0, mesh.vertex_capacity() - 1);
    std::uniform_real_distribution<double> u(-0.45, 0.45);
    for (int i = 0; i < 120; ++i) mesh.position(VertexId(pick(rng))) += Vec3(u(rng), u(rng), u(rng));
    time_passes("icosphere(6), 3D jitter of 120 vertices", mesh, 0.75, 1.25);
  }
  {
    Mesh mesh = lattice(224);  // 50625 vertices, 100352 faces
    std::mt19937 rng(2);
    std::uniform_int_distribution<std::uint32_t> pick(0, mesh.vertex_capacity() - 1);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int i = 0; i < 100; ++i) {
      const VertexId v(pick(rng));
      if (!mesh.is_boundary(v)) mesh.position(v) += Vec3(u(rng), u(rng), 0);
    }
    time_passes("lattice(224), planar jitter of 100 vertices", mesh, 0.8, 1.2);
  }
}

}  // namespace
}  // namespace evenmesh
