// The linear-system Laplacian smoothers: docs/method.md §2.3, the paper's "[17]-style" baseline ("the system
// Σ_j w_ij (v_i − v_j) = 0" with N_i·D_i = 0 and D_i = 0 on B, solved as one large system).
//
// How the systems are formed. Let C be the free-vertex k-ring Laplacian (row i: 1 at i, −ŵ_iu at each free u
// of the k-ring; fixed vertices are constants) and b_i = centroid_i − V_i (over the whole ring). Variant A's
// matrix is A = (C ⊗ I₃)·T with T = blockdiag(T_i1 T_i2), so AᵀA = Tᵀ(CᵀC ⊗ I₃)T: its 2×2 block (l, c) is
// S_lc · [T_la·T_cb] with the scalar S = CᵀC. We therefore multiply only the scalar matrices (a 9 times
// cheaper product than forming A and AᵀA) and expand S into the 2N_f × 2N_f normal matrix afterwards; A is
// never stored. Variant B solves with S itself. Either way the stored normal matrix has the size
// docs/method.md §2.3 predicts (2 × 2 blocks of CᵀC's pattern, i.e. ≈ 4N(1 + R_2k) entries), and that matrix and
// its factor are what the memory comparison with the explicit filter is about.
#include "engine/smooth/linear.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/topology.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#ifdef EVENMESH_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

namespace evenmesh {
namespace {

using Clock = std::chrono::steady_clock;
using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using SpMatRow = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Ring gathering works on fixed blocks of free vertices, so the assembled arrays (and everything after
// them) do not depend on how TBB schedules the blocks.
constexpr std::uint32_t kGatherBlock = 1024;

/// The Laplacian of one sweep, over the free vertices.
struct FreeLaplacian {
  std::vector<std::uint32_t> vertex;  ///< free index -> vertex slot
  SpMatRow c;                         ///< N_f × N_f: C_ii = 1, C_iu = −ŵ_iu for free u (sorted rows)
  Eigen::MatrixX3d b;                 ///< N_f × 3: the weighted k-ring centroid minus V_i
  std::vector<Vec3> t1, t2;           ///< the tangent frame of each free vertex
};

bool is_free(const Mesh& mesh, VertexId v, const std::vector<Vec3>& normals) {
  // Curve vertices (boundary, features) stay: the linear baseline has no 1-D step along a curve.
  return !mesh.is_deleted(v) && !mesh.is_isolated(v) && !mesh.on_curve(v) && !(mesh.vertex_flags(v) & kVertexLocked) &&
         normals[v.idx()].squaredNorm() > 0;
}

/// T1 = normalize(N × a) with a the coordinate axis least aligned with N, T2 = N × T1 (the frame linear.h
/// promises; any orthonormal frame would do, this one is well conditioned and reproducible).
std::pair<Vec3, Vec3> tangent_frame(const Vec3& n) {
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(n[d]) < std::abs(n[axis])) axis = d;
  const Vec3 t1 = n.cross(Vec3::Unit(axis)).normalized();
  return {t1, n.cross(t1)};
}

/// Builds C, b and the frames. The k-rings come from the same NeighborhoodCollector over the same adjacency
/// rows as the explicit filter, so both approaches see identical neighbourhoods and weights.
FreeLaplacian gather(const Mesh& mesh, int rings, const std::vector<Vec3>& normals, const VertexAdjacency& adjacency) {
  FreeLaplacian lap;
  const std::uint32_t nv = mesh.vertex_capacity();
  lap.vertex =
      parallel_filter(std::uint32_t(0), nv, [&](std::uint32_t v) { return is_free(mesh, VertexId(v), normals); });
  const std::uint32_t nf = std::uint32_t(lap.vertex.size());
  std::vector<std::uint32_t> free_index(nv, kInvalidIndex);
  parallel_for(
      std::uint32_t(0), nf, [&](std::uint32_t i) { free_index[lap.vertex[i]] = i; }, 8192);

  std::vector<double> ring_weight(std::size_t(rings) + 1, 0.0);
  for (int r = 1; r <= rings; ++r) ring_weight[std::size_t(r)] = 1.0 / r;

  lap.b.resize(nf, 3);
  lap.t1.resize(nf);
  lap.t2.resize(nf);
  struct BlockRows {
    std::vector<std::uint32_t> row_length;
    std::vector<std::pair<int, double>> entries;  // (column, value), rows one after the other
  };
  const std::uint32_t blocks = (nf + kGatherBlock - 1) / kGatherBlock;
  std::vector<BlockRows> block_rows(blocks);
  tbb::enumerable_thread_specific<NeighborhoodCollector> collectors;
  parallel_for(
      std::uint32_t(0), blocks,
      [&](std::uint32_t blk) {
        NeighborhoodCollector& collector = collectors.local();
        BlockRows& out = block_rows[blk];
        const std::uint32_t lo = blk * kGatherBlock, hi = std::min(nf, lo + kGatherBlock);
        out.row_length.reserve(hi - lo);
        for (std::uint32_t i = lo; i < hi; ++i) {
          const VertexId v(lap.vertex[i]);
          const auto ring = collector.k_ring(adjacency, v, rings);
          double weight_sum = 0;
          Vec3 acc = Vec3::Zero();
          for (const auto& e : ring) {
            weight_sum += ring_weight[std::size_t(e.ring)];
            acc += ring_weight[std::size_t(e.ring)] * mesh.position(e.vertex);
          }
          // A live, non-isolated vertex has at least one neighbour, so weight_sum > 0.
          const std::size_t first = out.entries.size();
          out.entries.emplace_back(int(i), 1.0);
          for (const auto& e : ring)
            if (const std::uint32_t u = free_index[e.vertex.idx()]; u != kInvalidIndex)
              out.entries.emplace_back(int(u), -ring_weight[std::size_t(e.ring)] / weight_sum);
          std::sort(out.entries.begin() + std::ptrdiff_t(first), out.entries.end());
          out.row_length.push_back(std::uint32_t(out.entries.size() - first));
          lap.b.row(i) = (acc / weight_sum - mesh.position(v)).transpose();
          std::tie(lap.t1[i], lap.t2[i]) = tangent_frame(normals[v.idx()]);
        }
      },
      1);

  // Count, scan, fill: the block rows go to their place in one compressed row-major matrix.
  std::vector<std::size_t> block_offset(blocks + 1, 0);
  for (std::uint32_t blk = 0; blk < blocks; ++blk)
    block_offset[blk + 1] = block_offset[blk] + block_rows[blk].entries.size();
  if (block_offset.back() > std::size_t(std::numeric_limits<int>::max()))
    throw InputError("linear smoother: the k-ring Laplacian exceeds 32-bit sparse indices");
  lap.c.resize(nf, nf);
  lap.c.resizeNonZeros(Eigen::Index(block_offset.back()));
  int* outer = lap.c.outerIndexPtr();
  int* inner = lap.c.innerIndexPtr();
  double* value = lap.c.valuePtr();
  outer[0] = 0;
  parallel_for(
      std::uint32_t(0), blocks,
      [&](std::uint32_t blk) {
        std::size_t pos = block_offset[blk];
        const std::uint32_t lo = blk * kGatherBlock;
        const BlockRows& in = block_rows[blk];
        for (std::size_t e = 0; e < in.entries.size(); ++e) {
          inner[pos + e] = in.entries[e].first;
          value[pos + e] = in.entries[e].second;
        }
        for (std::uint32_t r = 0; r < in.row_length.size(); ++r) {
          pos += in.row_length[r];
          outer[lo + r + 1] = int(pos);
        }
        std::vector<std::pair<int, double>>().swap(block_rows[blk].entries);  // free as we go: peak memory counts
      },
      1);
  return lap;
}

/// The normal matrix from S = CᵀC (column-major, full, symmetric): with p = 2 (Variant A) entry
/// (p·l + a, p·c + q) = S_lc · (T_l,a · T_c,q), with p = 1 (Variant B) it is S_lc; `shift` is added on the
/// diagonal. `lower` keeps only the lower triangle (what the direct solvers read).
SpMat expand_normal_matrix(const SpMat& s, int p, const FreeLaplacian& lap, double shift, bool lower) {
  const int nf = int(s.cols());
  const Eigen::Index n = Eigen::Index(p) * nf;
  const int* s_outer = s.outerIndexPtr();
  const int* s_inner = s.innerIndexPtr();
  const double* s_value = s.valuePtr();
  // Rows kept of column p·c + q, from column c of S (sorted ascending, the diagonal always present:
  // S_cc ≥ C_cc² = 1).
  auto first_entry = [&](int c) {
    if (!lower) return s_outer[c];
    return int(std::lower_bound(s_inner + s_outer[c], s_inner + s_outer[c + 1], c) - s_inner);
  };
  std::vector<std::size_t> count(std::size_t(n), 0);
  parallel_for(
      0, nf,
      [&](int c) {
        const std::size_t entries = std::size_t(s_outer[c + 1] - first_entry(c));
        for (int q = 0; q < p; ++q)
          count[std::size_t(p * c + q)] = std::size_t(p) * entries - (lower ? std::size_t(q) : 0);
      },
      4096);
  std::vector<std::size_t> offset;
  const std::size_t nnz = exclusive_scan(count, offset);
  if (nnz > std::size_t(std::numeric_limits<int>::max()))
    throw InputError("linear smoother: the normal matrix exceeds 32-bit sparse indices");
  std::vector<std::size_t>().swap(count);
  SpMat m(n, n);
  m.resizeNonZeros(Eigen::Index(nnz));
  int* outer = m.outerIndexPtr();
  int* inner = m.innerIndexPtr();
  double* value = m.valuePtr();
  for (Eigen::Index j = 0; j <= n; ++j) outer[j] = int(offset[std::size_t(j)]);
  parallel_for(
      0, nf,
      [&](int c) {
        const std::uint32_t cu = std::uint32_t(c);
        for (int q = 0; q < p; ++q) {
          const int col = p * c + q;
          const Vec3& tc = q == 0 ? lap.t1[cu] : lap.t2[cu];
          std::size_t pos = offset[std::size_t(col)];
          for (int k = first_entry(c); k < s_outer[c + 1]; ++k) {
            const int l = s_inner[k];
            for (int a = 0; a < p; ++a) {
              const int row = p * l + a;
              if (lower && row < col) continue;
              double v = s_value[k];
              if (p == 2) v *= (a == 0 ? lap.t1[std::uint32_t(l)] : lap.t2[std::uint32_t(l)]).dot(tc);
              if (row == col) v += shift;
              inner[pos] = row;
              value[pos] = v;
              ++pos;
            }
          }
        }
      },
      1024);
  return m;
}

#ifdef EVENMESH_HAVE_CHOLMOD
/// Eigen's supernodal CHOLMOD wrapper, with the factor's size exposed for the statistics.
class CholmodLlt : public Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> {
 public:
  [[nodiscard]] std::size_t factor_entries() const {
    if (m_cholmodFactor == nullptr) return 0;
    return m_cholmodFactor->is_super ? m_cholmodFactor->xsize : m_cholmodFactor->nzmax;
  }
  [[nodiscard]] std::size_t peak_bytes() { return cholmod().memory_usage; }
};
#endif

/// Solves m x = rhs (each column of rhs) with the chosen solver; fills the solver part of stats.
Eigen::MatrixXd solve(const SpMat& m, const Eigen::MatrixXd& rhs, Smoother smoother, const LinearSystemOptions& system,
                      LinearSmoothingStats& stats) {
  Eigen::MatrixXd x(rhs.rows(), rhs.cols());
  auto t = Clock::now();
  switch (smoother) {
    case Smoother::kLinearLdlt: {
      Eigen::SimplicialLDLT<SpMat, Eigen::Lower> ldlt;
      ldlt.compute(m);
      if (ldlt.info() != Eigen::Success) throw Error("linear smoother: the LDL^T factorisation failed");
      stats.factor_nonzeros = std::size_t(ldlt.matrixL().nestedExpression().nonZeros()) + std::size_t(m.rows());
      stats.factor_seconds += seconds_since(t);
      t = Clock::now();
      x = ldlt.solve(rhs);
      break;
    }
    case Smoother::kLinearCg: {
      Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
      cg.setTolerance(system.cg_tolerance);
      if (system.cg_max_iterations > 0) cg.setMaxIterations(system.cg_max_iterations);
      cg.compute(m);
      stats.factor_seconds += seconds_since(t);
      t = Clock::now();
      for (Eigen::Index j = 0; j < rhs.cols(); ++j) {
        x.col(j) = cg.solve(rhs.col(j));
        stats.cg_iterations += int(cg.iterations());
      }
      break;
    }
    case Smoother::kLinearCholmod: {
#ifdef EVENMESH_HAVE_CHOLMOD
      CholmodLlt llt;
      llt.compute(m);
      if (llt.info() != Eigen::Success) throw Error("linear smoother: the CHOLMOD factorisation failed");
      stats.factor_nonzeros = llt.factor_entries();
      stats.factor_seconds += seconds_since(t);
      t = Clock::now();
      x = llt.solve(rhs);
      stats.solver_peak_bytes = llt.peak_bytes();
      break;
#else
      throw InputError("this build has no CHOLMOD (SuiteSparse was not found when it was configured)");
#endif
    }
    case Smoother::kExplicit:
      throw InputError("linear_smoothing: Smoother::kExplicit is the explicit filter (tangential_smoothing)");
  }
  stats.solve_seconds += seconds_since(t);
  // The residual of the system actually solved; the direct solvers hold only the lower triangle.
  const Eigen::MatrixXd mx =
      smoother == Smoother::kLinearCg ? Eigen::MatrixXd(m * x) : Eigen::MatrixXd(m.selfadjointView<Eigen::Lower>() * x);
  const double rhs_norm = rhs.norm();
  stats.relative_residual = rhs_norm > 0 ? (mx - rhs).norm() / rhs_norm : 0.0;
  return x;
}

/// One sweep: normals, system, solve, move. Returns nothing; the statistics accumulate in stats.
void sweep(Mesh& mesh, int rings, const SmoothingOptions& options, const LinearSystemOptions& system,
           SmoothingScratch& scratch, LinearSmoothingStats& stats) {
  auto t = Clock::now();
  compute_vertex_normals(mesh, options.normals, scratch.normals);
  const FreeLaplacian lap = gather(mesh, rings, scratch.normals, scratch.adjacency);
  const Eigen::Index nf = Eigen::Index(lap.vertex.size());
  stats.free_vertices = std::size_t(nf);
  stats.laplacian_nonzeros = std::size_t(lap.c.nonZeros());
  stats.energy_before = lap.b.squaredNorm();
  if (nf == 0) {
    stats.unknowns = stats.matrix_nonzeros = stats.factor_nonzeros = 0;
    stats.energy_after = stats.relative_residual = 0;
    stats.assemble_seconds += seconds_since(t);
    return;
  }
  const bool exact = system.formulation == LinearFormulation::kExactLeastSquares;
  const bool lower = options.smoother != Smoother::kLinearCg;
  SpMat s = SpMat(lap.c.transpose() * lap.c);  // CᵀC, both triangles, sorted columns
  double mean_diagonal = 0;
  for (Eigen::Index i = 0; i < nf; ++i) mean_diagonal += s.coeff(i, i);
  mean_diagonal /= double(nf);  // diag(AᵀA) = diag(CᵀC) as well: the frame vectors are unit
  stats.regularization = system.regularization * mean_diagonal;
  const SpMat m = expand_normal_matrix(s, exact ? 2 : 1, lap, stats.regularization, lower);
  s = SpMat();  // free S before factoring
  stats.unknowns = std::size_t(m.rows());
  stats.matrix_nonzeros = std::size_t(m.nonZeros());

  // Right-hand sides. Variant A: Aᵀb = Tᵀ((Cᵀ ⊗ I₃) b). Variant B: Cᵀg + ω²V with g = C·V + b the fixed
  // vertices' contribution, so that C·X − g is the Laplacian of the moved mesh.
  Eigen::MatrixX3d v(nf, 3);
  for (Eigen::Index i = 0; i < nf; ++i) v.row(i) = mesh.position(VertexId(lap.vertex[std::size_t(i)])).transpose();
  Eigen::MatrixXd rhs;
  if (exact) {
    const Eigen::MatrixX3d y = lap.c.transpose() * lap.b;
    rhs.resize(2 * nf, 1);
    for (Eigen::Index i = 0; i < nf; ++i) {
      rhs(2 * i, 0) = lap.t1[std::size_t(i)].dot(y.row(i).transpose());
      rhs(2 * i + 1, 0) = lap.t2[std::size_t(i)].dot(y.row(i).transpose());
    }
  } else {
    const Eigen::MatrixX3d g = lap.c * v + lap.b;
    rhs = lap.c.transpose() * g + stats.regularization * v;
  }
  stats.assemble_seconds += seconds_since(t);

  const Eigen::MatrixXd x = solve(m, rhs, options.smoother, system, stats);

  // The displacement before lambda, exactly tangential in both variants.
  Eigen::MatrixX3d d(nf, 3);
  for (Eigen::Index i = 0; i < nf; ++i) {
    const std::size_t iu = std::size_t(i);
    Vec3 di;
    if (exact) {
      di = x(2 * i, 0) * lap.t1[iu] + x(2 * i + 1, 0) * lap.t2[iu];
    } else {
      const Vec3& n = scratch.normals[lap.vertex[iu]];
      di = (x.row(i) - v.row(i)).transpose();
      di -= di.dot(n) * n;
    }
    d.row(i) = di.transpose();
  }
  // |C·D − b|²: the Laplacian energy of the displacement that is applied (Variant A: |A z − b|²).
  stats.energy_after = (lap.c * d - lap.b).squaredNorm();
  parallel_for(
      Eigen::Index(0), nf,
      [&](Eigen::Index i) {
        mesh.position(VertexId(lap.vertex[std::size_t(i)])) += options.lambda * d.row(i).transpose();
      },
      8192);
}

}  // namespace

LinearSmoothingStats linear_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options,
                                      SmoothingScratch& scratch) {
  return linear_smoothing(mesh, rings, options, LinearSystemOptions{}, scratch);
}

LinearSmoothingStats linear_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options,
                                      const LinearSystemOptions& system, SmoothingScratch& scratch) {
  if (options.smoother == Smoother::kExplicit)
    throw InputError("linear_smoothing: Smoother::kExplicit is the explicit filter (tangential_smoothing)");
#ifndef EVENMESH_HAVE_CHOLMOD
  if (options.smoother == Smoother::kLinearCholmod)
    throw InputError("this build has no CHOLMOD (SuiteSparse was not found when it was configured)");
#endif
  if (rings < 1) throw InputError("linear_smoothing: rings must be >= 1");
  if (!(system.regularization > 0)) throw InputError("linear_smoothing: regularization must be > 0");
  LinearSmoothingStats stats;
  if (options.sweeps > 0) scratch.adjacency.build(mesh);  // the topology is fixed during the step
  for (int s = 0; s < options.sweeps; ++s) sweep(mesh, rings, options, system, scratch, stats);
  return stats;
}

bool linear_smoothing_has_cholmod() {
#ifdef EVENMESH_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

}  // namespace evenmesh
