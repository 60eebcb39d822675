#pragma once
// Per-atom Lennard-Jones potential of a point set (docs/method.md §5, [A20]; paper §4.1, Fig. 7), used to
// judge how uniform a dual ("carbon") mesh is.
// Design: docs/dual.md, "Evaluating the potential".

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

/// The Lennard-Jones pair potential V(r) = 4 epsilon [ (sigma / r)^12 - (sigma / r)^6 ], whose minimum is
/// -epsilon at r = 2^(1/6) sigma. +infinity at r = 0.
[[nodiscard]] double lennard_jones_pair(double r, double epsilon, double sigma);

/// Throws InputError for epsilon not finite, sigma not finite and > 0, or (with the cutoff) cutoff not finite
/// and > 0: what lennard_jones checks before any work, so that a caller can refuse them before reading its
/// input.
void check_options(const LennardJonesOptions& options);

/// Per-atom potentials of `atoms`: U_i = sum over j != i with r_ij < r_c of V(r_ij), r_c = cutoff * sigma
/// (every pair with no_cutoff). Coincident atoms (r = 0) contribute +infinity. O(n + pairs) time and O(n)
/// memory with the cutoff (a uniform grid), O(n^2) without; parallel over atoms. Bit-identical for any thread
/// count; the grid sums in another order than a loop over all pairs, so the two agree to rounding, not bit
/// for bit (docs/dual.md, "Evaluating the potential"). Re-entrant. Throws InputError for a non-finite
/// coordinate and for the options check_options() refuses.
LennardJonesResult lennard_jones(std::span<const Vec3> atoms, const LennardJonesOptions& options = {});

}  // namespace evenmesh
