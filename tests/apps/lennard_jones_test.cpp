// Per-atom Lennard-Jones potentials (engine/apps/lennard_jones.h): the pair potential, the grid against a
// brute-force sum, the no-cutoff mode, thread-count independence and the refusal of invalid options.
#include "engine/apps/lennard_jones.h"

#include "engine/apps/dual.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace evenmesh {
namespace {

constexpr double kEpsilon = 10.1, kSigma = 0.9;

/// n points uniform in [0, side)^3 from a fixed seed (mt19937's sequence is fixed by the standard; the
/// conversion to double is done here, not by a distribution whose algorithm is implementation-defined).
std::vector<Vec3> random_points(std::size_t n, double side, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&] { return double(rng()) / 4294967296.0; };
  std::vector<Vec3> p(n);
  for (Vec3& q : p) {
    const double x = uniform(), y = uniform(), z = uniform();
    q = side * Vec3(x, y, z);
  }
  return p;
}

struct BruteForce {
  std::vector<double> potential;
  std::vector<double> magnitude;  // sum of |V| per atom, the scale of its rounding error
  std::size_t pairs = 0;
};

/// The definition, literally: U_i = sum over j != i with r_ij < rc of V(r_ij).
BruteForce brute_force(const std::vector<Vec3>& atoms, double rc) {
  BruteForce b;
  b.potential.assign(atoms.size(), 0.0);
  b.magnitude.assign(atoms.size(), 0.0);
  for (std::size_t i = 0; i < atoms.size(); ++i)
    for (std::size_t j = 0; j < atoms.size(); ++j) {
      const double r = (atoms[i] - atoms[j]).norm();
      if (i == j || !(r < rc)) continue;
      const double v = lennard_jones_pair(r, kEpsilon, kSigma);
      b.potential[i] += v;
      b.magnitude[i] += std::abs(v);
      if (j > i) ++b.pairs;
    }
  return b;
}

TEST(LennardJonesPair, MinimumIsMinusEpsilonAtTwoToTheSixthSigma) {
  const double rmin = std::pow(2.0, 1.0 / 6.0) * kSigma;
  EXPECT_NEAR(rmin, 1.0102, 1e-4);
  EXPECT_NEAR(lennard_jones_pair(rmin, kEpsilon, kSigma), -kEpsilon, 1e-12);
  for (const double f : {0.9, 0.99, 0.999, 1.001, 1.01, 1.1, 2.0})
    EXPECT_GT(lennard_jones_pair(f * rmin, kEpsilon, kSigma), -kEpsilon) << f;
  EXPECT_NEAR(lennard_jones_pair(kSigma, kEpsilon, kSigma), 0.0, 1e-12);  // V(sigma) = 0
  EXPECT_GT(lennard_jones_pair(0.95 * kSigma, kEpsilon, kSigma), 0.0);    // repulsive inside sigma
  EXPECT_LT(lennard_jones_pair(2.5 * kSigma, kEpsilon, kSigma), 0.0);     // attractive tail
  EXPECT_NEAR(lennard_jones_pair(2.5 * kSigma, kEpsilon, kSigma),
              4 * kEpsilon * (std::pow(2.5, -12) - std::pow(2.5, -6)), 1e-12);
}

TEST(LennardJonesPair, CoincidentAtomsArePositiveInfinityNotNan) {
  EXPECT_EQ(lennard_jones_pair(0.0, kEpsilon, kSigma), std::numeric_limits<double>::infinity());
  EXPECT_EQ(lennard_jones_pair(1e-300, kEpsilon, kSigma), std::numeric_limits<double>::infinity());
  const std::vector<Vec3> atoms{Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(2, 2, 3)};
  for (const bool no_cutoff : {false, true}) {
    const LennardJonesResult r = lennard_jones(atoms, {.no_cutoff = no_cutoff});
    EXPECT_EQ(r.potential[0], std::numeric_limits<double>::infinity());
    EXPECT_EQ(r.max, std::numeric_limits<double>::infinity());
    EXPECT_FALSE(std::isnan(r.potential[2]));
  }
}

TEST(LennardJones, TwoAtomsAtTheMinimum) {
  const double rmin = std::pow(2.0, 1.0 / 6.0) * kSigma;
  const std::vector<Vec3> atoms{Vec3(0, 0, 0), Vec3(rmin, 0, 0)};
  const LennardJonesResult r = lennard_jones(atoms);
  ASSERT_EQ(r.potential.size(), 2u);
  EXPECT_NEAR(r.potential[0], -kEpsilon, 1e-12);
  EXPECT_NEAR(r.potential[1], -kEpsilon, 1e-12);
  EXPECT_NEAR(r.min, -kEpsilon, 1e-12);
  EXPECT_NEAR(r.max, -kEpsilon, 1e-12);
  EXPECT_NEAR(r.mean, -kEpsilon, 1e-12);
  EXPECT_EQ(r.pairs, 1u);
  // Beyond the cutoff the pair does not count at all.
  const std::vector<Vec3> apart{Vec3(0, 0, 0), Vec3(2.5 * kSigma * 1.0001, 0, 0)};
  const LennardJonesResult far = lennard_jones(apart);
  EXPECT_EQ(far.pairs, 0u);
  EXPECT_EQ(far.potential[0], 0.0);
}

TEST(LennardJones, EmptyInput) {
  const LennardJonesResult r = lennard_jones(std::vector<Vec3>{});
  EXPECT_TRUE(r.potential.empty());
  EXPECT_EQ(r.pairs, 0u);
  EXPECT_EQ(r.min, 0.0);
}

TEST(LennardJones, GridEqualsTheBruteForceSumWithinTheCutoff) {
  // 600 atoms in a box of 6 (about 2.7 cutoffs of 2.25 on a side): many pairs straddle cell borders.
  const std::vector<Vec3> atoms = random_points(600, 6.0, 12345);
  for (const double cutoff : {2.5, 1.3}) {
    SCOPED_TRACE(cutoff);
    const BruteForce expected = brute_force(atoms, cutoff * kSigma);
    const LennardJonesResult r = lennard_jones(atoms, {.cutoff = cutoff});
    EXPECT_EQ(r.pairs, expected.pairs);
    EXPECT_GT(r.pairs, 1000u);
    double min = std::numeric_limits<double>::infinity(), max = -min, sum = 0;
    for (std::size_t i = 0; i < atoms.size(); ++i) {
      EXPECT_NEAR(r.potential[i], expected.potential[i], 1e-12 * expected.magnitude[i] + 1e-300) << i;
      min = std::min(min, r.potential[i]);
      max = std::max(max, r.potential[i]);
      sum += r.potential[i];
    }
    EXPECT_EQ(r.min, min);
    EXPECT_EQ(r.max, max);
    EXPECT_NEAR(r.mean, sum / double(atoms.size()), 1e-9 * std::abs(sum / double(atoms.size())));
  }
}

TEST(LennardJones, NoCutoffEqualsTheGridWithACutoffBeyondTheDiameter) {
  const std::vector<Vec3> atoms = random_points(300, 5.0, 777);
  const LennardJonesResult all = lennard_jones(atoms, {.no_cutoff = true});
  EXPECT_EQ(all.pairs, 300u * 299u / 2u);
  const BruteForce expected = brute_force(atoms, std::numeric_limits<double>::infinity());
  // 5 * sqrt(3) < 9 < 10 sigma: every pair is inside the cutoff, so the sums run over the same pairs.
  const LennardJonesResult grid = lennard_jones(atoms, {.cutoff = 10.0});
  EXPECT_EQ(grid.pairs, all.pairs);
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    EXPECT_NEAR(all.potential[i], expected.potential[i], 1e-12 * expected.magnitude[i]) << i;
    EXPECT_NEAR(grid.potential[i], all.potential[i], 1e-12 * expected.magnitude[i]) << i;
  }
}

TEST(LennardJones, SparseClustersGrowTheCellsAndLoseNoPair) {
  // Two clusters 1e6 apart: a grid of 2.25-cells would have ~1e17 cells; the cells must grow instead.
  std::vector<Vec3> atoms = random_points(100, 3.0, 9);
  for (const Vec3& p : random_points(100, 3.0, 10)) atoms.push_back(p + Vec3(1e6, -1e6, 5e5));
  const BruteForce expected = brute_force(atoms, 2.5 * kSigma);
  const LennardJonesResult r = lennard_jones(atoms);
  EXPECT_EQ(r.pairs, expected.pairs);
  for (std::size_t i = 0; i < atoms.size(); ++i)
    EXPECT_NEAR(r.potential[i], expected.potential[i], 1e-12 * expected.magnitude[i] + 1e-300) << i;
}

TEST(LennardJones, APairJustInsideTheCutoffAcrossACellBorderIsFound) {
  // Found by search: with cells of side exactly r_c = 2.25 and the grid starting at x = -1000, these two
  // atoms 2.2499999999999964 apart land in cells 454 and 456, because (x + 1000) / 2.25 rounds up to 456.0
  // for the second one, and a 27-cell scan would miss their pair. Fillers 4 apart (no pairs among them)
  // keep the grid fine enough not to grow its cells.
  const Vec3 a(23.74999999999994, 0, 0), b(25.999999999999936, 0, 0);
  ASSERT_LT((b - a).squaredNorm(), 2.25 * 2.25);
  std::vector<Vec3> atoms{a, b};
  for (int i = 0; i < 250; ++i) atoms.push_back(Vec3(-1000.0 + 4.0 * i, 0, 0));
  const LennardJonesResult r = lennard_jones(atoms, {.sigma = 0.9, .cutoff = 2.5});
  EXPECT_EQ(r.pairs, 1u);
  EXPECT_NEAR(r.potential[0], lennard_jones_pair((b - a).norm(), kEpsilon, kSigma), 1e-12);
  EXPECT_EQ(r.potential[0], r.potential[1]);
}

TEST(LennardJones, SameResultForAnyThreadCount) {
  // The dual of an icosphere scaled so bonds are near 2^(1/6) sigma: realistic neighbourhoods.
  const Mesh mesh = test::make_mesh(test::icosphere(5, 50.0));
  std::vector<Vec3> atoms = make_dual(mesh).soup.positions;
  const std::vector<Vec3> random = random_points(2000, 12.0, 4);
  for (const bool no_cutoff : {false, true}) {
    const std::vector<Vec3>& input = no_cutoff ? random : atoms;
    const LennardJonesOptions options{.no_cutoff = no_cutoff};
    const LennardJonesResult one = run_with_threads(1, [&] { return lennard_jones(input, options); });
    for (const int threads : {2, 3, 8, 0}) {
      SCOPED_TRACE(threads);
      const LennardJonesResult many = run_with_threads(threads, [&] { return lennard_jones(input, options); });
      EXPECT_EQ(many.potential, one.potential);  // bit for bit
      EXPECT_EQ(many.min, one.min);
      EXPECT_EQ(many.max, one.max);
      EXPECT_EQ(many.mean, one.mean);
      EXPECT_EQ(many.pairs, one.pairs);
    }
  }
}

TEST(LennardJones, InvalidOptionsThrowInputError) {
  const std::vector<Vec3> atoms{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (const LennardJonesOptions& bad :
       {LennardJonesOptions{.sigma = 0}, LennardJonesOptions{.sigma = -1}, LennardJonesOptions{.sigma = nan},
        LennardJonesOptions{.sigma = inf}, LennardJonesOptions{.epsilon = nan}, LennardJonesOptions{.epsilon = inf},
        LennardJonesOptions{.cutoff = 0}, LennardJonesOptions{.cutoff = -2}, LennardJonesOptions{.cutoff = nan},
        LennardJonesOptions{.cutoff = inf}, LennardJonesOptions{.sigma = 1e300, .cutoff = 1e300}}) {
    EXPECT_THROW(check_options(bad), InputError);
    EXPECT_THROW((void)lennard_jones(atoms, bad), InputError);
  }
  // The cutoff does not matter without one.
  EXPECT_NO_THROW((void)lennard_jones(atoms, {.cutoff = nan, .no_cutoff = true}));
  // Non-finite coordinates.
  const std::vector<Vec3> bad_atoms{Vec3(0, 0, 0), Vec3(nan, 0, 0)};
  EXPECT_THROW((void)lennard_jones(bad_atoms), InputError);
  EXPECT_THROW((void)lennard_jones(bad_atoms, {.no_cutoff = true}), InputError);
  const std::vector<Vec3> huge{Vec3(-1.7e308, 0, 0), Vec3(1.7e308, 0, 0)};
  EXPECT_THROW((void)lennard_jones(huge), InputError);  // the extent overflows
}

}  // namespace
}  // namespace evenmesh
