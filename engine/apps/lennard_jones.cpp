// Per-atom Lennard-Jones potential: docs/method.md §5 and [A20] (cutoff 2.5 sigma through a uniform grid, and
// a no-cutoff check); paper §4.1 (epsilon = 10.1, sigma = 0.9).
#include "engine/apps/lennard_jones.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace evenmesh {
namespace {

/// V as a function of r^2: no square root, and the same expression for the grid and the all-pairs sums,
/// so both see bit-identical pair values.
inline double pair_from_squared(double r2, double epsilon, double sigma2) {
  const double s2 = sigma2 / r2;
  const double s6 = s2 * s2 * s2;
  // s6 (s6 - 1), not s6^2 - s6: at r = 0 (or once s6^2 overflows) the latter is inf - inf = NaN, which the
  // min/max summaries would silently skip; this form gives +inf, as the header promises.
  return 4.0 * epsilon * (s6 * (s6 - 1.0));
}

void check_atoms(std::span<const Vec3> atoms) {
  for (std::size_t i = 0; i < atoms.size(); ++i)
    if (!atoms[i].allFinite())
      throw InputError("Lennard-Jones: atom " + std::to_string(i) + " has a non-finite coordinate");
}

}  // namespace

void check_options(const LennardJonesOptions& o) {
  if (!std::isfinite(o.epsilon)) throw InputError("Lennard-Jones: epsilon must be a finite number");
  if (!std::isfinite(o.sigma) || o.sigma <= 0) throw InputError("Lennard-Jones: sigma must be a finite number > 0");
  if (!o.no_cutoff && (!std::isfinite(o.cutoff) || o.cutoff <= 0))
    throw InputError("Lennard-Jones: the cutoff must be a finite number > 0 (in units of sigma)");
  if (!o.no_cutoff && !std::isfinite(o.cutoff * o.sigma)) throw InputError("Lennard-Jones: cutoff * sigma overflows");
}

namespace {

struct Summary {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0;
};

void summarize(LennardJonesResult& r) {
  const std::size_t n = r.potential.size();
  if (n == 0) return;
  const Summary s = deterministic_reduce(
      std::size_t(0), n, Summary{},
      [&](Summary& acc, std::size_t i) {
        const double u = r.potential[i];
        acc.min = std::min(acc.min, u);
        acc.max = std::max(acc.max, u);
        acc.sum += u;
      },
      [](Summary a, const Summary& b) {
        a.min = std::min(a.min, b.min);
        a.max = std::max(a.max, b.max);
        a.sum += b.sum;
        return a;
      });
  r.min = s.min;
  r.max = s.max;
  r.mean = s.sum / double(n);
}

std::size_t sum_counts(const std::vector<std::uint32_t>& counts) {
  return deterministic_reduce(
      std::size_t(0), counts.size(), std::size_t(0), [&](std::size_t& acc, std::size_t i) { acc += counts[i]; },
      [](std::size_t a, std::size_t b) { return a + b; });
}

void all_pairs(std::span<const Vec3> atoms, const LennardJonesOptions& o, LennardJonesResult& r) {
  const std::size_t n = atoms.size();
  const double sigma2 = o.sigma * o.sigma;
  parallel_for(
      std::size_t(0), n,
      [&](std::size_t i) {
        double u = 0;
        for (std::size_t j = 0; j < n; ++j)
          if (j != i) u += pair_from_squared((atoms[j] - atoms[i]).squaredNorm(), o.epsilon, sigma2);
        r.potential[i] = u;
      },
      16);
  r.pairs = n * (n - 1) / 2;
}

void with_grid(std::span<const Vec3> atoms, const LennardJonesOptions& o, LennardJonesResult& r) {
  const std::size_t n = atoms.size();
  const double rc = o.cutoff * o.sigma, rc2 = rc * rc, sigma2 = o.sigma * o.sigma;

  Vec3 lo = atoms[0], hi = atoms[0];
  for (const Vec3& p : atoms) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(hi - lo).allFinite()) throw InputError("Lennard-Jones: the atoms' extent overflows the double range");
  // Cells of side h >= r_c, so every neighbour within r_c lies in the 27 cells around an atom. A sparse set
  // (extent much larger than r_c) would need a huge grid: grow h until there are at most 2n + 1 cells; the
  // result is the same, only the number of distance tests changes. h is r_c plus a relative margin far
  // above the rounding of (p - lo) / h: with h = r_c exactly, two atoms a hair closer than r_c could land
  // two cells apart after rounding, and their pair would be missed.
  const double limit = 2.0 * double(n) + 1.0;
  double h = rc * (1.0 + 1e-6);
  std::array<std::size_t, 3> dims{};
  while (true) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor((hi[k] - lo[k]) / h) + 1.0;
    if (cells <= limit) break;
    h *= 2;
  }
  for (int k = 0; k < 3; ++k) dims[k] = std::size_t(std::floor((hi[k] - lo[k]) / h)) + 1;
  const std::size_t num_cells = dims[0] * dims[1] * dims[2];
  const auto coord = [&](const Vec3& p, int k) {
    return std::min(dims[k] - 1, std::size_t(std::max(0.0, std::floor((p[k] - lo[k]) / h))));
  };
  const auto cell_of = [&](std::size_t x, std::size_t y, std::size_t z) { return (z * dims[1] + y) * dims[0] + x; };

  // Counting sort of the atoms by cell; within a cell, ascending atom index (a fixed order).
  std::vector<std::uint32_t> atom_cell(n);
  parallel_for(std::size_t(0), n, [&](std::size_t i) {
    atom_cell[i] = std::uint32_t(cell_of(coord(atoms[i], 0), coord(atoms[i], 1), coord(atoms[i], 2)));
  });
  std::vector<std::uint32_t> cell_count(num_cells, 0);
  for (const std::uint32_t c : atom_cell) ++cell_count[c];
  std::vector<std::uint32_t> cell_start;
  exclusive_scan(cell_count, cell_start);
  std::vector<std::uint32_t> sorted(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted[fill[atom_cell[i]]++] = std::uint32_t(i);
  }
  // Positions in cell order, so the inner loops read contiguous memory.
  std::vector<Vec3> sorted_pos(n);
  parallel_for(std::size_t(0), n, [&](std::size_t s) { sorted_pos[s] = atoms[sorted[s]]; });

  std::vector<std::uint32_t> later_neighbours(n, 0);
  parallel_for(
      std::size_t(0), n,
      [&](std::size_t i) {
        const Vec3& p = atoms[i];
        const std::size_t cx = coord(p, 0), cy = coord(p, 1), cz = coord(p, 2);
        double u = 0;
        std::uint32_t later = 0;
        for (std::size_t z = cz == 0 ? 0 : cz - 1; z <= std::min(cz + 1, dims[2] - 1); ++z)
          for (std::size_t y = cy == 0 ? 0 : cy - 1; y <= std::min(cy + 1, dims[1] - 1); ++y)
            for (std::size_t x = cx == 0 ? 0 : cx - 1; x <= std::min(cx + 1, dims[0] - 1); ++x) {
              const std::size_t c = cell_of(x, y, z);
              for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
                const std::uint32_t j = sorted[s];
                if (j == i) continue;
                const double r2 = (sorted_pos[s] - p).squaredNorm();
                if (!(r2 < rc2)) continue;
                u += pair_from_squared(r2, o.epsilon, sigma2);
                if (j > i) ++later;
              }
            }
        r.potential[i] = u;
        later_neighbours[i] = later;
      },
      256);
  r.pairs = sum_counts(later_neighbours);
}

}  // namespace

double lennard_jones_pair(double r, double epsilon, double sigma) {
  return pair_from_squared(r * r, epsilon, sigma * sigma);
}

LennardJonesResult lennard_jones(std::span<const Vec3> atoms, const LennardJonesOptions& options) {
  check_options(options);
  check_atoms(atoms);
  if (atoms.size() >= kInvalidIndex)
    throw InputError("Lennard-Jones: " + std::to_string(atoms.size()) + " atoms exceed the 32-bit index range");
  LennardJonesResult r;
  r.potential.assign(atoms.size(), 0.0);
  if (atoms.empty()) return r;
  if (options.no_cutoff)
    all_pairs(atoms, options, r);
  else
    with_grid(atoms, options, r);
  summarize(r);
  return r;
}

}  // namespace evenmesh
