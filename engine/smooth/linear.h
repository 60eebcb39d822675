#pragma once
// The linear-system Laplacian smoothers (ALGORITHM.md §8, the "[17]-style" baseline the paper compares its
// explicit filter with): the same k-ring, 1/ring-weighted, tangential and boundary-fixed displacement, but
// obtained by solving one sparse least-squares system per outer iteration instead of one explicit sweep.

#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"
#include "engine/smooth/tangential.h"

namespace evenmesh {

/// Statistics of one linear smoothing step (sizes and phases, for the memory/time benchmarks).
struct LinearSmoothingStats {
  std::size_t unknowns = 0;          ///< 2 per free vertex
  std::size_t matrix_nonzeros = 0;   ///< stored non-zeros of the normal matrix
  std::size_t factor_nonzeros = 0;   ///< of the LDL^T factor (direct solvers)
  int cg_iterations = 0;             ///< iterative solver
  double assemble_seconds = 0, factor_seconds = 0, solve_seconds = 0;
};

/// One linear smoothing step with options.smoother (anything but Smoother::kExplicit). Throws InputError
/// for a solver that this build does not have (CHOLMOD without SuiteSparse).
LinearSmoothingStats linear_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options, SmoothingScratch& scratch);

}  // namespace evenmesh
