// Post-processing: local edge-length energy minimisation around bad edges.
//
// Spec: docs/method.md §3.1 (post-processing, the n-th star of an edge), register entries A15–A17; the paper's
// §3.3, Eq. 1 (free energy) and Eq. 2 (tangent-plane constrained energy). Method:
//   * list the bad edges, order them by the number of bad edges near them (static list);
//   * per edge, minimise E1 over its region S with non-linear CG (PR+ by default) and an exact line search:
//     along a line every g_ij(t) = |P_i(t) − P_j(t)|² − m² is a quadratic in t, so E(t) is a quartic whose
//     global minimum on t >= 0 is found from the real roots of the cubic E'(t);
//   * regions are static (no topology change), so they are coloured by conflicts of their write sets (S)
//     and read sets (N(S) \ S); an order-preserving colouring makes the parallel schedule reproduce the
//     serial list order bit for bit. The list is set up and coloured in windows of
//     PostProcessOptions::region_window edges, which bounds the memory and gives the same result.

#include "engine/remesh/postprocess.h"

#include "engine/remesh/features.h"

#include "engine/geometry/triangle.h"

#include "engine/remesh/projection.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/topology.h"
#include "engine/schedule/coloring.h"
#include "engine/stats/edge_stats.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace evenmesh {
namespace post_detail {

void tangent_frame(const Vec3& n, Vec3& t1, Vec3& t2) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) < std::abs(n[k])) k = i;
  Vec3 axis = Vec3::Zero();
  axis[k] = 1;
  t1 = n.cross(axis).normalized();
  t2 = n.cross(t1);
}

void build_region(const Mesh& mesh, std::span<const std::uint32_t> free_vertices,
                  std::span<const std::uint32_t> fixed_vertices, PostPassKind kind, std::span<const Vec3> normals,
                  double m, Region& region, std::vector<std::uint32_t>& local) {
  const std::uint32_t nfree = std::uint32_t(free_vertices.size());
  region.free = nfree;
  region.dof = kind == PostPassKind::kTangent ? 2 : 3;
  region.m2 = m * m;
  region.position.clear();
  region.basis.clear();
  region.terms.clear();
  for (std::uint32_t a = 0; a < nfree; ++a) {
    const VertexId v(free_vertices[a]);
    local[v.idx()] = a;
    region.position.push_back(mesh.position(v));
    if (mesh.vertex_flags(v) & kVertexFeature) {  // along its curve only (is_fixed holds the others)
      region.basis.push_back(feature_tangent(mesh, v));
      region.basis.push_back(Vec3::Zero());
      region.basis.push_back(Vec3::Zero());
    } else if (kind == PostPassKind::kTangent) {
      Vec3 t1, t2;
      tangent_frame(normals[v.idx()], t1, t2);
      region.basis.push_back(t1);
      region.basis.push_back(t2);
      region.basis.push_back(Vec3::Zero());
    } else {
      region.basis.push_back(Vec3::UnitX());
      region.basis.push_back(Vec3::UnitY());
      region.basis.push_back(Vec3::UnitZ());
    }
  }
  for (std::size_t k = 0; k < fixed_vertices.size(); ++k) {
    local[fixed_vertices[k]] = nfree + std::uint32_t(k);
    region.position.push_back(mesh.position(VertexId(fixed_vertices[k])));
  }
  // E1 sums ordered pairs (i ∈ S, j ∈ N(i)): an edge inside S appears twice and is stored once with weight 2.
  for (std::uint32_t a = 0; a < nfree; ++a) {
    mesh.for_each_neighbor(VertexId(free_vertices[a]), [&](VertexId u) {
      const std::uint32_t b = local[u.idx()];
      EVENMESH_ASSERT(b != kInvalidIndex);
      if (b == kInvalidIndex) return;  // cannot happen when fixed_vertices ⊇ N(S) \ S
      if (b >= nfree) {
        region.terms.push_back({a, b, 1.0});
      } else if (a < b) {
        region.terms.push_back({a, b, 2.0});
      }
    });
  }
  for (std::uint32_t v : free_vertices) local[v] = kInvalidIndex;
  for (std::uint32_t v : fixed_vertices) local[v] = kInvalidIndex;
}

double region_energy(const Region& region, std::span<const Vec3> pos, std::span<double> grad,
                     std::vector<Vec3>& scratch) {
  const bool want_grad = !grad.empty();
  if (want_grad) scratch.assign(pos.size(), Vec3::Zero());
  double e = 0;
  for (const Region::Term& t : region.terms) {
    const Vec3 d = pos[t.a] - pos[t.b];
    const double sq = d.squaredNorm();
    const double g = !region.band      ? sq - region.m2
                     : sq > region.hi2 ? sq - region.hi2
                     : sq < region.lo2 ? sq - region.lo2
                                       : 0.0;
    e += t.w * g * g;
    if (want_grad) {
      const Vec3 f = (4 * t.w * g) * d;
      scratch[t.a] += f;
      scratch[t.b] -= f;
    }
  }
  if (want_grad) {
    const int dof = region.dof;
    for (std::uint32_t a = 0; a < region.free; ++a)
      for (int k = 0; k < dof; ++k) grad[std::size_t(a) * dof + k] = region.basis[3 * a + k].dot(scratch[a]);
  }
  return e;
}

std::array<double, 5> line_quartic(const Region& region, std::span<const Vec3> pos, std::span<const Vec3> dir) {
  std::array<double, 5> c{0, 0, 0, 0, 0};
  for (const Region::Term& t : region.terms) {
    const Vec3 d0 = pos[t.a] - pos[t.b];
    const Vec3 dd = dir[t.a] - dir[t.b];
    double target = region.m2;
    if (region.band) {
      // A model: each term keeps the side of the band it is on at t = 0 (terms inside count nothing).
      // minimize_region checks the true energy and backtracks when the model was too optimistic.
      const double sq = d0.squaredNorm();
      if (sq > region.hi2) {
        target = region.hi2;
      } else if (sq < region.lo2) {
        target = region.lo2;
      } else {
        continue;
      }
    }
    const double q0 = d0.squaredNorm() - target;
    const double q1 = 2 * d0.dot(dd);
    const double q2 = dd.squaredNorm();
    c[0] += t.w * q0 * q0;
    c[1] += 2 * t.w * q0 * q1;
    c[2] += t.w * (q1 * q1 + 2 * q0 * q2);
    c[3] += 2 * t.w * q1 * q2;
    c[4] += t.w * q2 * q2;
  }
  return c;
}

double quartic_argmin(const std::array<double, 5>& c) {
  for (double x : c)
    if (!std::isfinite(x)) return 0.0;
  if (!(c[4] > 0)) {
    // Degree <= 3: bounded below on t >= 0 with an interior minimum only in the convex quadratic case.
    if (c[3] == 0 && c[2] > 0 && c[1] < 0) {
      const double t = -c[1] / (2 * c[2]);
      return std::isfinite(t) ? t : 0.0;
    }
    return 0.0;
  }
  // E(t) - E(0), evaluated without c0 so that nearby candidates compare without cancellation.
  const auto delta = [&](double t) { return t * (c[1] + t * (c[2] + t * (c[3] + t * c[4]))); };
  const auto d1 = [&](double t) { return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4]))); };
  const auto d2 = [&](double t) { return 2 * c[2] + t * (6 * c[3] + t * (12 * c[4])); };

  // Fujiwara's bound on the moduli of the roots of E'(t) / (4 c4) = t³ + b2 t² + b1 t + b0: beyond it E' > 0.
  const double lead = 4 * c[4];
  const double b2 = 3 * c[3] / lead, b1 = 2 * c[2] / lead, b0 = c[1] / lead;
  double hi = 2 * std::max({std::abs(b2), std::sqrt(std::abs(b1)), std::cbrt(std::abs(b0) / 2)});
  if (!std::isfinite(hi) || !(hi > 0)) return 0.0;        // hi = 0: E' = 4 c4 t³ >= 0, the minimum is at 0
  for (int i = 0; i < 64 && !(d1(hi) > 0); ++i) hi *= 2;  // only when hi hits a root exactly (rounding)
  if (!(d1(hi) > 0) || !std::isfinite(hi)) return 0.0;

  // E' is monotone between consecutive roots of E''(t) = 2 (6 c4 t² + 3 c3 t + c2).
  std::array<double, 4> breaks{};
  int nb = 0;
  breaks[nb++] = 0;
  {
    const double qa = 6 * c[4], qb = 3 * c[3], qc = c[2];
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));  // stable quadratic roots
      double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0 && r1 < hi) breaks[nb++] = r1;
      if (r2 > 0 && r2 < hi && r2 != r1) breaks[nb++] = r2;
    }
  }
  breaks[nb++] = hi;

  constexpr double kEps = std::numeric_limits<double>::epsilon();
  // Safeguarded Newton on an interval where E' increases from < 0 to >= 0 (exactly one root).
  const auto root = [&](double lo, double up) {
    double t = 0.5 * (lo + up);
    for (int it = 0; it < 200; ++it) {
      const double f = d1(t);
      if (f == 0) return t;
      if (f < 0) {
        lo = t;
      } else {
        up = t;
      }
      double tn = t - f / d2(t);
      if (!(tn > lo && tn < up)) tn = 0.5 * (lo + up);
      if (std::abs(tn - t) <= 4 * kEps * std::abs(t)) return tn;
      t = tn;
    }
    return t;
  };

  double best_t = 0, best_delta = 0;
  for (int k = 0; k + 1 < nb; ++k) {
    const double lo = breaks[k], up = breaks[k + 1];
    if (!(d1(lo) < 0 && d1(up) >= 0)) continue;  // E' does not go from - to +: no local minimum inside
    const double t = root(lo, up);
    const double dt = delta(t);
    if (t > 0 && std::isfinite(dt) && dt < best_delta) {
      best_delta = dt;
      best_t = t;
    }
  }
  return best_t;
}

namespace {
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
}  // namespace

CgResult minimize_region(const Region& region, CgVariant variant, int max_iterations, CgWorkspace& work,
                         double tolerance) {
  const std::size_t n = region.unknowns();
  const int dof = region.dof;
  work.pos.assign(region.position.begin(), region.position.end());
  work.trial.assign(region.position.begin(), region.position.end());  // the fixed part never changes
  work.dir.assign(region.position.size(), Vec3::Zero());
  work.g.resize(n);
  work.g_new.resize(n);
  work.p.resize(n);

  CgResult res;
  double e = region_energy(region, work.pos, work.g, work.grad_pos);
  res.e_start = res.e_end = e;
  if (!std::isfinite(e) || n == 0) return res;

  for (std::size_t k = 0; k < n; ++k) work.p[k] = -work.g[k];
  bool steepest = true;
  std::size_t since_restart = 0;
  // Converged when the gradient has shrunk by `tolerance` from its start. The test must be relative: E1
  // scales with length^4 and its gradient with length^3, so an absolute threshold stops every solve at once
  // on a mesh measured in small units (a scan in metres with sub-millimetre edges).
  const double g_start = std::sqrt(dot(work.g, work.g));
  for (int iter = 0; iter < max_iterations; ++iter) {
    const double gg = dot(work.g, work.g);
    if (!(std::sqrt(gg) > tolerance * g_start)) break;
    if (!(dot(work.g, work.p) < 0)) {  // not a descent direction: restart
      for (std::size_t k = 0; k < n; ++k) work.p[k] = -work.g[k];
      steepest = true;
      since_restart = 0;
    }
    // The direction in position space, scaled to unit max-norm so the quartic is well scaled in t.
    double scale = 0;
    for (std::uint32_t a = 0; a < region.free; ++a) {
      Vec3 d = Vec3::Zero();
      for (int k = 0; k < dof; ++k) d += work.p[std::size_t(a) * dof + k] * region.basis[3 * a + k];
      work.dir[a] = d;
      scale = std::max(scale, d.cwiseAbs().maxCoeff());
    }
    if (!(scale > 0) || !std::isfinite(scale)) break;
    const double inv = 1 / scale;
    for (std::uint32_t a = 0; a < region.free; ++a) work.dir[a] *= inv;

    double t = quartic_argmin(line_quartic(region, work.pos, work.dir));
    ++res.iterations;
    double e_new = 0;
    bool accepted = false;
    // E1 is a quartic along the line, so its minimiser is exact; the band energy is only piecewise quartic
    // and its model may overshoot a kink: halve the step until the true energy decreases.
    for (int tries = 0; tries < (region.band ? 12 : 1) && t > 0 && !accepted; ++tries, t *= 0.5) {
      for (std::uint32_t a = 0; a < region.free; ++a) work.trial[a] = work.pos[a] + t * work.dir[a];
      e_new = region_energy(region, work.trial, work.g_new, work.grad_pos);
      accepted = e_new < e;  // false for NaN; rounding can make a predicted decrease vanish
    }
    if (!accepted) {
      if (steepest) break;
      for (std::size_t k = 0; k < n; ++k) work.p[k] = -work.g[k];
      steepest = true;
      since_restart = 0;
      continue;
    }
    std::swap(work.pos, work.trial);  // both hold the same fixed part

    double beta = 0;
    if (variant == CgVariant::kFletcherReeves) {
      beta = dot(work.g_new, work.g_new) / gg;
    } else {
      double num = 0;
      for (std::size_t k = 0; k < n; ++k) num += work.g_new[k] * (work.g_new[k] - work.g[k]);
      beta = std::max(0.0, num / gg);
    }
    if (++since_restart >= n || !std::isfinite(beta)) {
      beta = 0;
      since_restart = 0;
    }
    const double decrease = e - e_new;
    const double e_old = e;
    e = e_new;
    std::swap(work.g, work.g_new);
    if (decrease < 1e-12 * e_old) break;
    for (std::size_t k = 0; k < n; ++k) work.p[k] = -work.g[k] + beta * work.p[k];
    steepest = beta == 0;
  }
  res.e_end = e;
  return res;
}

}  // namespace post_detail

namespace {

using post_detail::CgWorkspace;
using post_detail::Region;

bool is_bad_length(double len, double emin, double emax) { return len < emin || len > emax; }

void check_pass_arguments(double emin, double emax, const PostProcessOptions& options) {
  if (!(std::isfinite(emin) && std::isfinite(emax) && emin > 0 && emax > emin))
    throw InputError("postprocess: need 0 < emin < emax, got emin = " + std::to_string(emin) +
                     ", emax = " + std::to_string(emax));
  if (options.star_rings < 1)
    throw InputError("postprocess: star_rings must be >= 1, got " + std::to_string(options.star_rings));
  if (options.max_cg_iterations < 0)
    throw InputError("postprocess: max_cg_iterations must be >= 0, got " + std::to_string(options.max_cg_iterations));
}

// The static description of one listed edge's region.
struct RegionSetup {
  std::vector<std::uint32_t> free;   // W = S(e), in BFS order
  std::vector<std::uint32_t> fixed;  // R = N(S) \ S
};

struct SetupScratch {
  NeighborhoodCollector collector;
  std::vector<VertexId> star;
  SmallVertexSet star_set, free_set, ring_set;
};

struct SolveScratch {
  Region region;
  CgWorkspace work;
  std::vector<std::uint32_t> local;  // vertex -> local index (kInvalidIndex between regions)
};

// S_n(e) as a vertex list: the iterated star, or the vertices within distance <= n of the endpoints.
void collect_star(const Mesh& mesh, HalfedgeId h, const PostProcessOptions& options, SetupScratch& s) {
  s.star.clear();
  s.star_set.clear();
  if (options.star == EdgeStarMode::kIteratedStar) {
    for (const auto& entry : s.collector.edge_star(mesh, h, options.star_rings)) {
      s.star.push_back(entry.vertex);
      s.star_set.insert(entry.vertex);
    }
    return;
  }
  for (VertexId v : {mesh.from_vertex(h), mesh.to_vertex(h)})
    if (s.star_set.insert(v)) s.star.push_back(v);
  std::size_t ring_begin = 0;
  for (int r = 1; r <= options.star_rings; ++r) {
    const std::size_t ring_end = s.star.size();
    for (std::size_t i = ring_begin; i < ring_end; ++i)
      mesh.for_each_neighbor(s.star[i], [&](VertexId u) {
        if (s.star_set.insert(u)) s.star.push_back(u);
      });
    ring_begin = ring_end;
  }
}

void accumulate(PostProcessStats& total, const PostProcessStats& pass, bool first) {
  if (first) total.bad_before = pass.bad_before;
  total.listed_edges += pass.listed_edges;
  total.solved_regions += pass.solved_regions;
  total.cg_iterations += pass.cg_iterations;
  total.bad_after = pass.bad_after;
}

}  // namespace

namespace {

// What distinguishes the paper's passes from the enforcement's band passes.
struct PassEnergy {
  bool band = false;
  double lo = 0, hi = 0;                        // the band (band passes only)
  const ReferenceSurface* reference = nullptr;  // project solved tangent regions onto it
};

PostProcessStats run_pass(Mesh& mesh, PostPassKind kind, double emin, double emax, const PostProcessOptions& options,
                          const PassEnergy& energy, const std::vector<HalfedgeId>* listed = nullptr,
                          const Checkpoint& checkpoint = {}) {
  check_pass_arguments(emin, emax, options);
  const double m = 0.5 * (emin + emax);
  PostProcessStats stats;
  std::vector<HalfedgeId> own_list;
  if (!listed) {
    own_list = scoped_bad_edges(mesh, emin, emax, options.scope);
  } else if (options.scope.restricts()) {
    own_list = *listed;
    std::erase_if(own_list, [&](HalfedgeId h) { return options.scope.excludes(mesh, h); });
  }
  const std::vector<HalfedgeId>& bad = listed && !options.scope.restricts() ? *listed : own_list;
  stats.bad_before = stats.listed_edges = bad.size();
  if (bad.empty()) return stats;

  // ---- priorities (read-only, parallel): the star of every listed edge, the bad edges it touches, and for
  //      the tangent pass the vertices that will need a normal. The stars are not kept: set up for a whole
  //      list of millions of edges (a large mesh after few iterations) they took gigabytes, so they are
  //      collected again below, one window of the priority list at a time ----
  const std::size_t count = bad.size();
  const bool tangent = kind == PostPassKind::kTangent;
  const std::uint32_t capacity = mesh.vertex_capacity();
  std::vector<std::uint32_t> priority(count);
  std::vector<std::uint8_t> in_star(tangent ? capacity : 0, 0);
  std::atomic<std::size_t> star_entries{0};
  tbb::enumerable_thread_specific<SetupScratch> setup_scratch;
  parallel_for(
      std::size_t(0), count,
      [&](std::size_t i) {
        SetupScratch& s = setup_scratch.local();
        collect_star(mesh, bad[i], options, s);
        // Priority: bad edges with one (kTouching) or both (kInside) endpoints in S_n(e), each counted once.
        std::uint32_t p = 0;
        for (VertexId v : s.star) {
          const Vec3& pv = mesh.position(v);
          mesh.for_each_neighbor(v, [&](VertexId u) {
            if (!is_bad_length((mesh.position(u) - pv).norm(), emin, emax)) return;
            const bool inside = s.star_set.contains(u);
            if (options.priority == PostPriority::kTouching) {
              p += (!inside || v.idx() < u.idx()) ? 1u : 0u;
            } else {
              p += (inside && v.idx() < u.idx()) ? 1u : 0u;
            }
          });
          if (tangent) std::atomic_ref<std::uint8_t>(in_star[v.idx()]).store(1, std::memory_order_relaxed);
        }
        priority[i] = p;
        star_entries.fetch_add(s.star.size(), std::memory_order_relaxed);
      },
      16);

  // Frames come from the normals at the start of the pass (docs/method.md §3.1); a vertex without a normal
  // has no tangent plane and is held fixed. Only star vertices need one: when the stars cover a small part
  // of the mesh (the enforcement's later rounds, a few dozen bad edges on a large mesh), only theirs are
  // computed, which gives the same values as computing all of them.
  std::vector<Vec3> normals;
  if (tangent) {
    if (4 * star_entries.load() >= capacity) {
      compute_vertex_normals(mesh, NormalWeighting::kAngle, normals);
    } else {
      const std::vector<std::uint32_t> list =
          parallel_filter(std::uint32_t(0), capacity, [&](std::uint32_t v) { return in_star[v] != 0; });
      compute_vertex_normals(mesh, NormalWeighting::kAngle, list, normals);
    }
  }
  in_star = {};
  const auto is_fixed = [&](VertexId v) {
    if (mesh.is_boundary(v) || (mesh.vertex_flags(v) & kVertexLocked) != 0) return true;
    if (mesh.vertex_flags(v) & kVertexFeature) return feature_tangent(mesh, v).squaredNorm() == 0;
    return tangent && normals[v.idx()] == Vec3::Zero();
  };

  // Static priority list: descending priority, ties by edge index (bad is in ascending edge order).
  std::vector<std::uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return priority[a] > priority[b]; });
  priority = {};

  // ---- windows of the priority list: set up, colour and solve. The colouring is order-preserving (of two
  //      conflicting regions the earlier one runs first), so each window's run equals running its regions
  //      in list order, and so does the sequence of windows: the result does not depend on the window size
  //      (test PostProcess.ParallelEqualsSerialBitwise), only the memory, which is that of one window.
  //      The stars depend on the topology alone and the fixed vertices on the start normals, so a window
  //      set up late sees the same sets as one set up at the start. ----
  const std::size_t window = std::max<std::size_t>(1, options.region_window);
  std::vector<RegionSetup> setups;
  ConflictOps ops;
  std::vector<std::uint8_t> solved;
  std::vector<std::size_t> iterations;
  tbb::enumerable_thread_specific<SolveScratch> scratch;
  for (std::size_t first = 0; first < count; first += window) {
    const std::size_t n = std::min(window, count - first);
    const std::uint32_t* listed_order = order.data() + first;  // window entry k is listed edge listed_order[k]
    setups.resize(n);
    // Free set W = S(e) minus the fixed vertices, in BFS order, and read set R = N(W) \ W (parallel).
    parallel_for(
        std::size_t(0), n,
        [&](std::size_t k) {
          SetupScratch& s = setup_scratch.local();
          RegionSetup& out = setups[k];
          out.free.clear();
          out.fixed.clear();
          collect_star(mesh, bad[listed_order[k]], options, s);
          s.free_set.clear();
          s.ring_set.clear();
          for (VertexId v : s.star)
            if (!is_fixed(v)) {
              out.free.push_back(v.idx());
              s.free_set.insert(v);
            }
          for (std::uint32_t vi : out.free)
            mesh.for_each_neighbor(VertexId(vi), [&](VertexId u) {
              if (!s.free_set.contains(u) && s.ring_set.insert(u)) out.fixed.push_back(u.idx());
            });
        },
        16);
    ops.clear();
    {
      std::size_t writes = 0, reads = 0;
      for (const RegionSetup& r : setups) {
        writes += r.free.size();
        reads += r.fixed.size();
      }
      ops.reserve(n, writes, reads);
    }
    for (const RegionSetup& r : setups) ops.add(r.free, r.fixed);
    const ColorClasses classes = color_conflicts(ops, capacity, ColoringRule::kOrderPreserving);

    solved.assign(n, 0);
    iterations.assign(n, 0);
    for (std::uint32_t c = 0; c < classes.num_colors(); ++c) {
      if (checkpoint) checkpoint();
      const std::span<const std::uint32_t> members = classes.class_ops(c);
      parallel_for(
          std::size_t(0), members.size(),
          [&](std::size_t k) {
            const std::uint32_t op = members[k];
            const std::span<const std::uint32_t> free = ops.writes(op), fixed = ops.reads(op);
            if (free.empty()) return;
            // Reads only this op's own vertices or fixed ones, which nobody writes: race-free.
            const HalfedgeId h = bad[listed_order[op]];
            if (options.skip_good_edges && !is_bad_length(edge_length(mesh, h), emin, emax)) return;
            SolveScratch& s = scratch.local();
            if (s.local.size() != capacity) s.local.assign(capacity, kInvalidIndex);
            post_detail::build_region(mesh, free, fixed, kind, normals, m, s.region, s.local);
            if (energy.band) {
              s.region.band = true;
              s.region.lo2 = energy.lo * energy.lo;
              s.region.hi2 = energy.hi * energy.hi;
            }
            const post_detail::CgResult res = post_detail::minimize_region(
                s.region, options.cg, options.max_cg_iterations, s.work, options.cg_tolerance);
            solved[op] = 1;
            iterations[op] = res.iterations;
            if (!(res.e_end < res.e_start)) return;  // no improvement: keep the old positions
            if (energy.reference && kind == PostPassKind::kTangent) {
              // Back onto the surface, then judge the projected positions with the true energy.
              for (std::size_t a = 0; a < free.size(); ++a) {
                if (mesh.vertex_flags(VertexId(free[a])) & kVertexFeature) {  // onto the feature polylines
                  const SegmentHit hit = energy.reference->boundary().closest_point(s.work.pos[a]);
                  if (hit.valid()) s.work.pos[a] = hit.point;
                  continue;
                }
                const ClosestHit hit = energy.reference->triangles().closest_point(s.work.pos[a]);
                if (hit.valid()) s.work.pos[a] = hit.point;
              }
              std::vector<Vec3>& trial = s.work.trial;
              trial.assign(s.region.position.begin(), s.region.position.end());
              for (std::size_t a = 0; a < free.size(); ++a) trial[a] = s.work.pos[a];
              const double e_projected = post_detail::region_energy(s.region, trial, {}, s.work.grad_pos);
              if (!(e_projected < res.e_start)) return;
            }
            if (options.monotone) {
              // Never trade: a solution that leaves more of the region's edges outside [emin, emax] is dropped.
              const auto bad_terms = [&](auto position_of) {
                std::size_t bad_count = 0;
                for (const auto& t : s.region.terms)
                  bad_count += is_bad_length((position_of(t.a) - position_of(t.b)).norm(), emin, emax);
                return bad_count;
              };
              const std::size_t before =
                  bad_terms([&](std::uint32_t i) -> const Vec3& { return s.region.position[i]; });
              const std::size_t after = bad_terms([&](std::uint32_t i) -> const Vec3& {
                return i < s.region.free ? s.work.pos[i] : s.region.position[i];
              });
              if (after > before) return;
            }
            for (std::size_t a = 0; a < free.size(); ++a)
              if (!s.work.pos[a].allFinite()) return;  // never write NaN (E finite makes this unreachable)
            // Never fold: every face around the moved vertices keeps its orientation. E1 only sees lengths, and
            // on a flat part its optimum can push a vertex across a neighbour's edge (a coplanar overlap, a
            // self-intersection the report counts). s.local maps this op's free vertices while checking.
            for (std::uint32_t a = 0; a < free.size() && options.fold_guard; ++a) s.local[free[a]] = a;
            bool folds = false;
            const double tiny_area2 = 1e-24 * emax * emax * emax * emax;  // (1e-12 emax^2)^2, twice-area squared
            const auto moved = [&](VertexId u) -> const Vec3& {
              const std::uint32_t a = s.local[u.idx()];
              return a < free.size() ? s.work.pos[a] : mesh.position(u);
            };
            for (std::size_t a = 0; a < free.size() && !folds && options.fold_guard; ++a)
              mesh.for_each_face(VertexId(free[a]), [&](FaceId f) {
                const VertexId x = mesh.face_vertex(f, 0), y = mesh.face_vertex(f, 1), z = mesh.face_vertex(f, 2);
                const Vec3 before = area_vector2(mesh.position(x), mesh.position(y), mesh.position(z));
                const Vec3 after = area_vector2(moved(x), moved(y), moved(z));
                // A face already degenerate has no orientation to keep (and must stay free to open up).
                if (before.squaredNorm() > tiny_area2 && !(before.dot(after) > 0)) folds = true;
                // Nor fold an edge over (edge_folds: its faces' normals more than 90 degrees apart, where they
                // were not; a feature edge, a crease, folded flat): the edges with a moved endpoint, whose
                // other face lies in the region's read set too.
                for (int corner = 0; corner < 3 && !folds; ++corner) {
                  const HalfedgeId e = Mesh::halfedge(f, corner), o = mesh.opposite(e);
                  if (!o.valid() || (s.local[mesh.from_vertex(e).idx()] >= free.size() &&
                                     s.local[mesh.to_vertex(e).idx()] >= free.size()))
                    continue;
                  const VertexId w = mesh.opposite_vertex(o);
                  const Vec3 other_before = area_vector2(mesh.position(mesh.from_vertex(o)),
                                                         mesh.position(mesh.to_vertex(o)), mesh.position(w));
                  const Vec3 other_after = area_vector2(moved(mesh.from_vertex(o)), moved(mesh.to_vertex(o)), moved(w));
                  if (edge_folds(before, other_before, after, other_after, 0,
                                 (mesh.halfedge_flags(e) & kEdgeFeature) != 0))
                    folds = true;
                }
                return !folds;
              });
            if (options.fold_guard)
              for (std::uint32_t v : free) s.local[v] = kInvalidIndex;
            if (folds) return;
            for (std::size_t a = 0; a < free.size(); ++a) mesh.position(VertexId(free[a])) = s.work.pos[a];
          },
          1);
    }
    for (std::size_t k = 0; k < n; ++k) {
      stats.solved_regions += solved[k];
      stats.cg_iterations += iterations[k];
    }
  }
  stats.bad_after = scoped_bad_count(mesh, emin, emax, options.scope);
  return stats;
}

}  // namespace

PostProcessStats postprocess_pass(Mesh& mesh, PostPassKind kind, double emin, double emax,
                                  const PostProcessOptions& options, const Checkpoint& checkpoint) {
  return run_pass(mesh, kind, emin, emax, options, PassEnergy{}, nullptr, checkpoint);
}

PostProcessStats band_pass(Mesh& mesh, PostPassKind kind, double emin, double emax, double margin,
                           const PostProcessOptions& options, const ReferenceSurface* reference,
                           const std::vector<HalfedgeId>* bad_edges, const Checkpoint& checkpoint) {
  const double inset = margin * (emax - emin);
  return run_pass(mesh, kind, emin, emax, options, PassEnergy{true, emin + inset, emax - inset, reference}, bad_edges,
                  checkpoint);
}

PostProcessResult postprocess(Mesh& mesh, double emin, double emax, const PostProcessOptions& options) {
  check_pass_arguments(emin, emax, options);
  if (options.constrained_passes < 0 || options.free_passes < 0)
    throw InputError("postprocess: pass counts must be >= 0");
  PostProcessResult result;
  const auto idle = [&](PostProcessStats& s) {
    s.bad_before = s.bad_after = scoped_bad_count(mesh, emin, emax, options.scope);
  };
  if (!options.enabled) {
    idle(result.constrained);
    result.free = result.constrained;
    return result;
  }
  if (options.constrained_passes == 0) idle(result.constrained);
  for (int i = 0; i < options.constrained_passes; ++i)
    accumulate(result.constrained, postprocess_pass(mesh, PostPassKind::kTangent, emin, emax, options), i == 0);
  if (options.free_passes == 0) idle(result.free);
  for (int i = 0; i < options.free_passes; ++i)
    accumulate(result.free, postprocess_pass(mesh, PostPassKind::kFree, emin, emax, options), i == 0);
  return result;
}

double edge_length_energy(const Mesh& mesh, double m) {
  const double m2 = m * m;
  double e = 0;
  for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi) {
    const VertexId v(vi);
    if (mesh.is_deleted(v) || mesh.is_isolated(v)) continue;
    const Vec3& p = mesh.position(v);
    mesh.for_each_neighbor(v, [&](VertexId u) {
      const double g = (mesh.position(u) - p).squaredNorm() - m2;
      e += g * g;
    });
  }
  return e;
}

}  // namespace evenmesh
