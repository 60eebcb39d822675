#include "engine/remesh/placement.h"

#include <cmath>

namespace evenmesh {

double placement_energy(const Vec3& a, const Vec3& b, std::span<const Vec3> neighbors, double target, double t) {
  const Vec3 p = a + t * (b - a);
  double f = 0;
  for (const Vec3& v : neighbors) {
    const double r = (p - v).norm() - target;
    f += r * r;
  }
  return f;
}

double optimal_segment_parameter(const Vec3& a, const Vec3& b, std::span<const Vec3> neighbors, double target) {
  constexpr int kSamples = 11;
  auto f = [&](double t) { return placement_energy(a, b, neighbors, target, t); };
  int best = 0;
  double best_f = f(0.0);
  for (int i = 1; i < kSamples; ++i) {
    const double fi = f(double(i) / (kSamples - 1));
    if (fi < best_f) {
      best_f = fi;
      best = i;
    }
  }
  double lo = double(std::max(best - 1, 0)) / (kSamples - 1);
  double hi = double(std::min(best + 1, kSamples - 1)) / (kSamples - 1);
  // Golden-section search on [lo, hi]; the best sample is kept if the search does not beat it.
  const double inv_phi = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - inv_phi * (hi - lo), x2 = lo + inv_phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-6) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - inv_phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + inv_phi * (hi - lo);
      f2 = f(x2);
    }
  }
  const double t = 0.5 * (lo + hi);
  return f(t) <= best_f ? t : double(best) / (kSamples - 1);
}

}  // namespace evenmesh
