#pragma once
// The linear-system Laplacian smoothers (the "[17]-style" baseline the paper compares its explicit filter
// with): the same k-ring, 1/ring-weighted, tangential and boundary-fixed displacement as the filter, obtained
// by solving one sparse least-squares system per outer iteration instead of one explicit sweep.
// Design: docs/method.md §2.3 ("The linear-system alternative").

#include "engine/mesh/mesh.h"
#include "engine/smooth/smoothing_options.h"
#include "engine/smooth/tangential.h"

#include <cstddef>

namespace evenmesh {

/// Which system the linear smoother solves (docs/method.md §2.3). z = (α, β) are the free vertices'
/// tangential unknowns (linear_smoothing()).
///  * Variant A, kExactLeastSquares: z minimises
///      Σ_i |(V_i + D_i) − Σ_u ŵ_iu (V_u + D_u)|² + μ|z|²,   ŵ_iu = (1/ring(i,u)) / Σ_u (1/ring(i,u)),
///    μ = regularization · mean(diag(AᵀA)); solved through the normal matrix AᵀA + μI (2 N_f unknowns).
///  * Variant B, kSoft: X minimises |L X|² + ω²|X − V|² over the free vertices (L: the free rows of the same
///    k-ring Laplacian, fixed vertices as constants), ω² = regularization · mean(diag(LᵀL)); the matrix
///    LᵀL + ω²I (N_f unknowns) is factored once for the 3 coordinates; then the normal component of X − V is
///    removed.
enum class LinearFormulation {
  kExactLeastSquares,  ///< Variant A: tangential unknowns, exact constraints, Tikhonov μ (default)
  kSoft,               ///< Variant B: (LᵀL + ω²I) X = ω²V per coordinate, normal part removed afterwards
};

/// Knobs of the linear smoother that SmoothingOptions does not carry (the remesher uses the defaults).
struct LinearSystemOptions {
  LinearFormulation formulation = LinearFormulation::kExactLeastSquares;
  /// μ (Variant A) or ω² (Variant B) relative to the mean diagonal of AᵀA (resp. LᵀL); > 0.
  double regularization = 1e-2;
  double cg_tolerance = 1e-8;  ///< relative residual |M z − r| / |r| at which CG stops
  int cg_max_iterations = 0;   ///< 0: Eigen's default (twice the number of unknowns)
};

/// Statistics of one linear smoothing step (sizes and phases, for the memory/time benchmarks). With several
/// sweeps, sizes and residuals describe the last sweep, times and iterations are summed.
struct LinearSmoothingStats {
  std::size_t unknowns = 0;         ///< 2 per free vertex (Variant A), 1 per free vertex (Variant B)
  std::size_t matrix_nonzeros = 0;  ///< stored non-zeros of the normal matrix (lower triangle for the direct
                                    ///< solvers, both triangles for CG)
  std::size_t factor_nonzeros = 0;  ///< of the LDL^T / LL^T factor (direct solvers)
  int cg_iterations = 0;            ///< iterative solver
  double assemble_seconds = 0, factor_seconds = 0, solve_seconds = 0;  ///< wall clock; assembly includes normals
  std::size_t free_vertices = 0;                                       ///< N_f
  std::size_t laplacian_nonzeros = 0;  ///< non-zeros of the free-vertex k-ring Laplacian C (= L_ff)
  double regularization = 0;           ///< the absolute μ (Variant A) or ω² (Variant B) used
  double relative_residual = 0;        ///< |M z − r| / |r| of the solution (0 when r = 0)
  double energy_before = 0;            ///< |b|², the k-ring Laplacian energy of the free vertices at D = 0
  double energy_after = 0;             ///< the same energy at the displacement applied, before lambda scaling
                                       ///< (Variant A: |A z − b|²; Variant B: after its normal part is removed)
  std::size_t solver_peak_bytes = 0;   ///< CHOLMOD's own peak (cholmod_common::memory_usage); 0 otherwise
};

/// One linear smoothing step with options.smoother (anything but Smoother::kExplicit).
///
/// The unknowns are the free vertices (live, not isolated, not on the boundary, not kVertexLocked, with a
/// non-zero normal); every other vertex is a constant. The normals are the angle- (or area-) weighted vertex
/// normals of the mesh at the start of the sweep, left in scratch.normals exactly as tangential_smoothing()
/// leaves them (the remesher's projection reuses them). Each free vertex i has the tangent frame
/// T1 = normalize(N × a) (a: the coordinate axis least aligned with N), T2 = N × T1, and moves by
/// D_i = α_i T1 + β_i T2 (times options.lambda), so every displacement is exactly tangential. options.sweeps
/// solves are made (each with fresh normals, frames and system); sweeps = 0 does nothing.
///
/// Serial Eigen (no OpenMP); the ring gathering runs on TBB in fixed blocks, so the result is bit-identical
/// for any thread count. (Debian's CHOLMOD links OpenMP and sizes its own thread team from OMP_NUM_THREADS,
/// outside the caller's TBB arena; its supernodal factor with the reference BLAS gave the same bits for any
/// TBB count.) Throws InputError for a solver that this build does not have (CHOLMOD without SuiteSparse)
/// and for Smoother::kExplicit; Error when a direct factorisation fails (the matrix is SPD by construction).
LinearSmoothingStats linear_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options,
                                      SmoothingScratch& scratch);

/// The same with explicit LinearSystemOptions (formulation, regularisation, CG tolerance).
LinearSmoothingStats linear_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options,
                                      const LinearSystemOptions& system, SmoothingScratch& scratch);

/// True when this build can run Smoother::kLinearCholmod.
[[nodiscard]] bool linear_smoothing_has_cholmod();

}  // namespace evenmesh
