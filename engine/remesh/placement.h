#pragma once
// Optimal placement of the new (split) or surviving (collapse) vertex on the operated segment
// (the paper's §3.1, docs/method.md §2.1): P(t) = a + t (b - a), t in [0, 1], minimising
//     f(t) = sum_j ( |P(t) - V_j| - c )^2
// over the vertices V_j the placed vertex will be connected to. f is smooth but not always unimodal, so
// 11 uniform samples pick a bracket, then golden-section search refines it to 1e-6.

#include "engine/core/types.h"

#include <span>

namespace evenmesh {

/// The t in [0, 1] minimising f. Deterministic; O(|neighbors| · 40).
[[nodiscard]] double optimal_segment_parameter(const Vec3& a, const Vec3& b, std::span<const Vec3> neighbors,
                                               double target);

/// f(t) itself (exposed for tests).
[[nodiscard]] double placement_energy(const Vec3& a, const Vec3& b, std::span<const Vec3> neighbors, double target,
                                      double t);

}  // namespace evenmesh
