#pragma once
// Small geometric kernels on triangles. All inline: they sit in the innermost loops.

#include "engine/core/types.h"

#include <algorithm>
#include <cmath>

namespace evenmesh {

/// Twice the area vector (unnormalised normal) of triangle abc.
inline Vec3 area_vector2(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

inline double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * area_vector2(a, b, c).norm(); }

/// Unit normal of triangle abc, or zero for a degenerate triangle.
inline Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = area_vector2(a, b, c);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

/// Whether two faces with (unnormalised) normals n1 and n2 turn by more than the angle whose cosine is
/// cos_max; a degenerate face, with no normal, counts as turned. The sign of the dot product decides most
/// pairs without a square root (at 90 degrees, all of them): the fold guards run it on every edge.
inline bool turns_more(const Vec3& n1, const Vec3& n2, double cos_max) {
  const double dot = n1.dot(n2);
  if (cos_max >= 0 && dot < 0) return true;
  if (cos_max <= 0 && dot > 0) return false;
  const double norms2 = n1.squaredNorm() * n2.squaredNorm();
  if (!(norms2 > 0)) return true;
  return dot < cos_max * std::sqrt(norms2);
}

/// Cosine of the turn past which a crease counts as folded flat (160 degrees). A crease may turn by whatever
/// angle the input gives it (up to 150 degrees on the cheese), so the fold guards cannot hold it to their
/// ordinary angle; but two faces that turn by more than this lie almost on each other, and a mesh whose crease
/// folds that far has a self-intersection there or next to it.
inline constexpr double kCreaseFoldCos = -0.93969262078590838;

/// Whether the edge between two faces folds when their (unnormalised) normals go from f0, g0 to f1, g1. An
/// ordinary edge folds when it now turns by more than the angle whose cosine is cos_max and did not before. A
/// crease (a feature edge) folds when it now turns past kCreaseFoldCos and by more than before: so a crease
/// folded already may still open, and a degenerate face before the move, with no orientation, folds nothing.
inline bool edge_folds(const Vec3& f0, const Vec3& g0, const Vec3& f1, const Vec3& g1, double cos_max, bool crease) {
  if (!crease) return turns_more(f1, g1, cos_max) && !turns_more(f0, g0, cos_max);
  if (!turns_more(f1, g1, kCreaseFoldCos)) return false;
  const double before2 = f0.squaredNorm() * g0.squaredNorm(), now2 = f1.squaredNorm() * g1.squaredNorm();
  if (!(before2 > 0)) return false;
  if (!(now2 > 0)) return true;
  return f1.dot(g1) / std::sqrt(now2) < f0.dot(g0) / std::sqrt(before2);
}

/// Interior angle at a of triangle abc, in radians (0 for degenerate input).
inline double corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  const double s = u.cross(v).norm(), d = u.dot(v);
  return (s == 0 && d == 0) ? 0.0 : std::atan2(s, d);
}

/// atan2(y, x) for y >= 0 (an angle in [0, pi]) to 2e-6 rad, with plain arithmetic: a few times faster
/// than std::atan2 and bit-identical wherever IEEE arithmetic is. For weights, not for geometry.
inline double fast_angle(double y, double x) {
  const double ax = std::abs(x);
  if (y == 0 && ax == 0) return 0.0;
  // atan of the ratio in [0, 1], then octant fix-up.
  const bool swap = y > ax;
  const double z = swap ? ax / y : y / ax;
  const double z2 = z * z;
  // Near-minimax polynomial for atan on [0, 1] (max error 1.7e-6 rad; fitted by iterated weighted least squares).
  double a =
      z * (0.9999772197 + z2 * (-0.3326228334 +
                                z2 * (0.1935403890 + z2 * (-0.1164264863 + z2 * (0.0526473386 + z2 * -0.0117191265)))));
  if (swap) a = 1.5707963267948966 - a;
  return x < 0 ? 3.141592653589793 - a : a;
}

/// The interior angle at a of triangle abc via fast_angle (for angle-weighted normals).
inline double corner_angle_fast(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  return fast_angle(u.cross(v).norm(), u.dot(v));
}

/// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, §5.1.5), and its
/// barycentric coordinates (weights of a, b, c).
struct TrianglePoint {
  Vec3 point;
  Vec3 barycentric;
};

inline Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double* t_out = nullptr);

/// Degenerate triangles (a zero-length edge, collinear corners: scans have many) have no interior; their
/// closest point is the closest point of their three edges. Kept out of line of the fast path below.
inline TrianglePoint closest_point_on_degenerate_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double t_ab = 0, t_bc = 0, t_ca = 0;
  const Vec3 q_ab = closest_point_on_segment(p, a, b, &t_ab), q_bc = closest_point_on_segment(p, b, c, &t_bc),
             q_ca = closest_point_on_segment(p, c, a, &t_ca);
  const double d_ab = (q_ab - p).squaredNorm(), d_bc = (q_bc - p).squaredNorm(), d_ca = (q_ca - p).squaredNorm();
  if (d_ab <= d_bc && d_ab <= d_ca) return {q_ab, {1 - t_ab, t_ab, 0}};
  if (d_bc <= d_ca) return {q_bc, {0, 1 - t_bc, t_bc}};
  return {q_ca, {t_ca, 0, 1 - t_ca}};
}

inline TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, {1, 0, 0}};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, {0, 1, 0}};
  const double vc = d1 * d4 - d3 * d2;
  // Each division below has a denominator that vanishes only on a degenerate triangle: then the edge
  // formula is 0/0 (a zero-length edge) and the triangle is handled as its three edges.
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    if (!(d1 - d3 > 0)) return closest_point_on_degenerate_triangle(p, a, b, c);
    const double v = d1 / (d1 - d3);
    return {a + v * ab, {1 - v, v, 0}};
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, {0, 0, 1}};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    if (!(d2 - d6 > 0)) return closest_point_on_degenerate_triangle(p, a, b, c);
    const double w = d2 / (d2 - d6);
    return {a + w * ac, {1 - w, 0, w}};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    if (!((d4 - d3) + (d5 - d6) > 0)) return closest_point_on_degenerate_triangle(p, a, b, c);
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), {0, 1 - w, w}};
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) return closest_point_on_degenerate_triangle(p, a, b, c);
  const double denom = 1.0 / sum;
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, {1 - v - w, v, w}};
}

/// The point of segment ab closest to p, and its parameter t in [0, 1].
inline Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double* t_out) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  if (t_out) *t_out = t;
  return a + t * ab;
}

}  // namespace evenmesh
