#pragma once
// Per-atom Lennard-Jones potential of a point set (docs/method.md §5, [A20]; paper §4.1, Fig. 7), used to
// judge how uniform a dual ("carbon") mesh is.
//
//   V(r) = 4 epsilon [ (sigma / r)^12 - (sigma / r)^6 ]     (minimum -epsilon at r = 2^(1/6) sigma)
//   U_i  = sum over j != i with r_ij < r_c of V(r_ij),       r_c = cutoff * sigma
//
// With a cutoff, neighbours are found through a uniform grid of cubic cells of side at least r_c (larger
// when the point set is sparse, so the grid never has more than about 2n + 1 cells), scanning the 27 cells
// around each atom. With no_cutoff every pair counts (O(n^2); meant for checking and small inputs).
//
// Determinism: every atom sums its own neighbours serially in a fixed order (cells in z, y, x order, atoms
// of a cell by ascending index; or j ascending without cutoff), and min / max / mean come from deterministic
// reductions, so the result is bit-identical for any thread count. The cutoff and no-cutoff sums run over
// the same pairs (r < r_c) but in different orders, so they agree to rounding, not bit for bit.
// Coincident atoms (r = 0) contribute +infinity.
//
// Complexity: O(n + pairs) time with the cutoff (O(n) memory), O(n^2) without. Parallel over atoms.
// Thread safety: re-entrant.
// Errors: InputError for a non-finite coordinate, epsilon not finite, sigma not finite and > 0, or (with
// the cutoff) cutoff not finite and > 0.

#include "engine/core/types.h"

#include <cstddef>
#include <span>
#include <vector>

namespace evenmesh {

/// [A21] The mean edge of the paper's Egea, for which its epsilon and sigma were chosen: a mesh's dual
/// vertices are scaled by this over the reference's mean edge before the potential is evaluated, so that
/// every mesh is compared at the same nominal density (docs/dual.md, "Length scale").
inline constexpr double kPaperMeanEdge = 2.25;

/// The factor that puts a mesh whose (reference) mean edge is `mean_edge` into the paper's units.
[[nodiscard]] inline double paper_unit_scale(double mean_edge) { return kPaperMeanEdge / mean_edge; }

struct LennardJonesOptions {
  double epsilon = 10.1;   ///< well depth (energy units); the paper's value
  double sigma = 0.9;      ///< length at which V = 0 (length units of the atoms); the paper's value
  double cutoff = 2.5;     ///< r_c in units of sigma: pairs at r >= cutoff * sigma are ignored
  bool no_cutoff = false;  ///< every pair counts (O(n^2)); cutoff is then ignored
};

struct LennardJonesResult {
  std::vector<double> potential;      ///< per atom U_i = sum_{j != i, r_ij < r_c} V(r_ij)
  double min = 0, max = 0, mean = 0;  ///< over atoms (all 0 for no atoms)
  std::size_t pairs = 0;              ///< unordered pairs {i, j} that contributed (r_ij < r_c, or all pairs)
};

/// The Lennard-Jones pair potential V(r) (see the header comment). +infinity at r = 0.
[[nodiscard]] double lennard_jones_pair(double r, double epsilon, double sigma);

/// Throws InputError for the invalid options listed under "Errors" above (what lennard_jones checks before
/// any work), so that a caller can refuse them before reading its input.
void check_options(const LennardJonesOptions& options);

/// Per-atom potentials of `atoms` (see the header comment for the definition, order and cost).
LennardJonesResult lennard_jones(std::span<const Vec3> atoms, const LennardJonesOptions& options = {});

}  // namespace evenmesh
