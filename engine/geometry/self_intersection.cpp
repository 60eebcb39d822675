#include "engine/geometry/self_intersection.h"

#include "engine/core/error.h"
#include "engine/core/morton.h"
#include "engine/core/parallel.h"
#include "engine/core/pod_vector.h"
#include "engine/mesh/mesh.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <string>
#include <utility>

namespace evenmesh {
namespace {

// ---- predicates ---------------------------------------------------------------------------------------------
// Each sign is first taken from the double-precision value when it exceeds Shewchuk's forward error bound
// ("Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997: |computed -
// exact| <= bound · permanent, the rounded differences included); otherwise the determinant is evaluated
// exactly. The exact stage expands it into products of the differences when those are exact (nearby points:
// 6 triple products for orient3d, 2 products for orient2d), else of the input coordinates (24 and 6), writes
// each product exactly as a sum of doubles (error-free transformations) and adds those into a fixed-point
// accumulator wide enough for every double, whose sign is the exact sign. Exact while no product underflows
// (non-zero coordinates above about 1e-100 in magnitude).

constexpr double kEpsilon = 0x1p-53;
constexpr double kOrient3dBound = (7.0 + 56.0 * kEpsilon) * kEpsilon;
constexpr double kOrient2dBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;

/// a·b = hi + lo exactly (barring overflow and underflow).
struct TwoProduct {
  double hi, lo;
};
inline TwoProduct two_product(double a, double b) {
  const double x = a * b;
#if defined(__FMA__)
  return {x, std::fma(a, b, -x)};
#else
  // Dekker's product with Veltkamp's split; the build has no FMA, so the compiler cannot contract it.
  const auto split = [](double v, double& hi, double& lo) {
    const double c = 134217729.0 * v;  // 2^27 + 1
    hi = c - (c - v);
    lo = v - hi;
  };
  double ahi, alo, bhi, blo;
  split(a, ahi, alo);
  split(b, bhi, blo);
  // Shewchuk's Two_Product_Tail: every step is exact in this order.
  const double err1 = x - ahi * bhi;
  const double err2 = err1 - alo * bhi;
  const double err3 = err2 - ahi * blo;
  return {x, alo * blo - err3};
#endif
}

/// x = a - b rounded; *exact tells whether it is a - b exactly (Knuth's two-sum tail is zero).
inline double diff(double a, double b, bool& exact) {
  const double x = a - b;
  const double bv = a - x, av = x + bv;
  exact &= (a - av) + (bv - b) == 0;
  return x;
}

/// An exact sum of doubles: two's-complement fixed point with 32-bit digits held in 64-bit limbs (carries are
/// resolved once, at the end), from bit 2^-1140 (below the smallest denormal's unit 2^-1074) to 2^428 (sums
/// of products of three coordinates <= 1e30 stay far below).
class ExactSum {
 public:
  void add(double d) {
    if (d == 0) return;
    // d = ±u·2^e with an integer mantissa u < 2^53, read from the bits.
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(d);
    const bool negative = (bits >> 63) != 0;
    const int biased = int((bits >> 52) & 0x7ff);
    std::uint64_t u = bits & ((std::uint64_t(1) << 52) - 1);
    int e = -1074;  // denormal
    if (biased != 0) {
      u |= std::uint64_t(1) << 52;
      e = biased - 1075;
    }
    const int pos = e - kLowestBit;  // bit position of u's unit
    // u·2^shift as digits of limbs k, k+1, k+2: its low 32 bits and its high 21 bits, each shifted (< 2^63).
    const int k = pos / 32, shift = pos % 32;
    const std::uint64_t low = (u & 0xffffffffu) << shift, high = (u >> 32) << shift;
    add_digit(k, low & 0xffffffffu, negative);
    add_digit(k + 1, (low >> 32) + (high & 0xffffffffu), negative);
    add_digit(k + 2, high >> 32, negative);
    lowest_ = std::min(lowest_, k);
    highest_ = std::max(highest_, k + 2);
  }
  void add_product(double a, double b) {
    const TwoProduct p = two_product(a, b);
    add(p.hi);
    add(p.lo);
  }
  void add_product(double a, double b, double c) {
    const TwoProduct ab = two_product(a, b);
    const TwoProduct h = two_product(ab.hi, c), l = two_product(ab.lo, c);
    add(h.hi);
    add(h.lo);
    add(l.hi);
    add(l.lo);
  }
  [[nodiscard]] int sign() const {
    std::int64_t carry = 0;
    bool nonzero = false;
    for (int k = lowest_; k <= highest_; ++k) {  // the limbs outside are zero
      const std::int64_t v = limbs_[k] + carry;
      nonzero |= (v & 0xffffffff) != 0;
      carry = v >> 32;  // floor division (arithmetic shift)
    }
    return carry < 0 ? -1 : (carry > 0 || nonzero) ? 1 : 0;
  }

 private:
  void add_digit(int k, std::uint64_t digit, bool negative) {
    limbs_[k] += negative ? -std::int64_t(digit) : std::int64_t(digit);  // digit < 2^33
  }

  static constexpr int kLowestBit = -1140;
  static constexpr int kLimbs = (428 - kLowestBit) / 32 + 1;
  std::int64_t limbs_[kLimbs] = {};
  int lowest_ = kLimbs, highest_ = -1;
};

/// Exact sign of det[x; y; z] = x·(y × z), accumulated with factor s (+1 or -1).
void add_triple(ExactSum& sum, const Vec3& x, const Vec3& y, const Vec3& z, double s) {
  sum.add_product(s * x.x(), y.y(), z.z());
  sum.add_product(-s * x.x(), y.z(), z.y());
  sum.add_product(s * x.y(), y.z(), z.x());
  sum.add_product(-s * x.y(), y.x(), z.z());
  sum.add_product(s * x.z(), y.x(), z.y());
  sum.add_product(-s * x.z(), y.y(), z.x());
}

}  // namespace

namespace detail {

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  ExactSum sum;
  // Nearby points (the usual case) have exact differences: then the 6 triple products of the differences.
  bool exact = true;
  const double adx = diff(a.x(), d.x(), exact), ady = diff(a.y(), d.y(), exact), adz = diff(a.z(), d.z(), exact);
  const double bdx = diff(b.x(), d.x(), exact), bdy = diff(b.y(), d.y(), exact), bdz = diff(b.z(), d.z(), exact);
  const double cdx = diff(c.x(), d.x(), exact), cdy = diff(c.y(), d.y(), exact), cdz = diff(c.z(), d.z(), exact);
  if (exact) {
    sum.add_product(adx, bdy, cdz);
    sum.add_product(-adx, bdz, cdy);
    sum.add_product(bdx, cdy, adz);
    sum.add_product(-bdx, cdz, ady);
    sum.add_product(cdx, ady, bdz);
    sum.add_product(-cdx, adz, bdy);
    return sum.sign();
  }
  // Otherwise from the coordinates: det[a-d; b-d; c-d] = [a,b,c] - [a,b,d] + [a,c,d] - [b,c,d], with
  // [x,y,z] = x·(y × z).
  add_triple(sum, a, b, c, 1);
  add_triple(sum, a, b, d, -1);
  add_triple(sum, a, c, d, 1);
  add_triple(sum, b, c, d, -1);
  return sum.sign();
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), bdx = b.x() - d.x(), cdx = c.x() - d.x();
  const double ady = a.y() - d.y(), bdy = b.y() - d.y(), cdy = c.y() - d.y();
  const double adz = a.z() - d.z(), bdz = b.z() - d.z(), cdz = c.z() - d.z();
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                           (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                           (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
  const double bound = kOrient3dBound * permanent;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  // Every product zero: a difference is exactly zero in each (for example four points in a plane z = const).
  if (permanent == 0) return 0;
  return orient3d_exact(a, b, c, d);
}

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  ExactSum sum;
  bool exact = true;
  const double acx = diff(ax, cx, exact), acy = diff(ay, cy, exact), bcx = diff(bx, cx, exact),
               bcy = diff(by, cy, exact);
  if (exact) {
    sum.add_product(acx, bcy);
    sum.add_product(-acy, bcx);
    return sum.sign();
  }
  // (a - c) × (b - c) = ax·by - ax·cy - cx·by - ay·bx + ay·cx + cy·bx.
  sum.add_product(ax, by);
  sum.add_product(-ax, cy);
  sum.add_product(-cx, by);
  sum.add_product(-ay, bx);
  sum.add_product(ay, cx);
  sum.add_product(cy, bx);
  return sum.sign();
}

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double left = (ax - cx) * (by - cy), right = (ay - cy) * (bx - cx);
  const double det = left - right;
  const double bound = kOrient2dBound * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  if (bound == 0) return 0;  // both products zero, as above
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

}  // namespace detail

namespace {

using detail::orient3d;

/// A point projected onto a coordinate plane.
struct P2 {
  double x, y;
};

/// Drops coordinate `axis`; the remaining two in cyclic order, so a face whose normal has a positive
/// component `axis` stays counter-clockwise.
P2 project(const Vec3& v, int axis) { return {v[(axis + 1) % 3], v[(axis + 2) % 3]}; }

/// Sign of the orientation of abc (positive: counter-clockwise).
int orient2d(const P2& a, const P2& b, const P2& c) { return detail::orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

/// A coordinate plane on which the non-degenerate triangle abc keeps a non-zero area, for the coplanar
/// tests: that of the largest component of its normal, unless rounding made that component's exact value 0.
int projection_axis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).cwiseAbs();
  const int first = n.x() >= n.y() ? (n.x() >= n.z() ? 0 : 2) : (n.y() >= n.z() ? 1 : 2);
  for (int k = 0; k < 3; ++k) {
    const int axis = (first + k) % 3;
    if (orient2d(project(a, axis), project(b, axis), project(c, axis)) != 0) return axis;
  }
  return first;  // degenerate: callers exclude it
}

// ---- coplanar tests (2-D, closed) ----------------------------------------------------------------------------

/// p within the bounding box of segment ab: on the segment when p is already known to be on its line.
bool in_box(const P2& a, const P2& b, const P2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool segments_meet(const P2& a, const P2& b, const P2& c, const P2& d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d), o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) || (o3 == 0 && in_box(c, d, a)) ||
         (o4 == 0 && in_box(c, d, b));
}

/// p in the closed triangle t (non-degenerate in this projection).
bool in_triangle(const P2 (&t)[3], const P2& p) {
  const int s0 = orient2d(t[0], t[1], p), s1 = orient2d(t[1], t[2], p), s2 = orient2d(t[2], t[0], p);
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

/// Closed segment ab against closed triangle t: an end inside, or a crossing of an edge.
bool segment_meets_triangle_2d(const P2& a, const P2& b, const P2 (&t)[3]) {
  if (in_triangle(t, a) || in_triangle(t, b)) return true;
  for (int i = 0; i < 3; ++i)
    if (segments_meet(a, b, t[i], t[(i + 1) % 3])) return true;
  return false;
}

/// Two closed coplanar triangles: an edge of one meets an edge of the other, or one contains the other
/// (then it contains any of its vertices).
bool triangles_meet_2d(const P2 (&p)[3], const P2 (&q)[3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3])) return true;
  return in_triangle(q, p[0]) || in_triangle(p, q[0]);
}

bool coplanar_triangles_meet(const std::array<Vec3, 3>& p, const std::array<Vec3, 3>& q, int axis) {
  const P2 p2[3] = {project(p[0], axis), project(p[1], axis), project(p[2], axis)};
  const P2 q2[3] = {project(q[0], axis), project(q[1], axis), project(q[2], axis)};
  return triangles_meet_2d(p2, q2);
}

// ---- 3-D tests (closed) --------------------------------------------------------------------------------------

/// Closed segment ab against the closed non-degenerate triangle t.
bool segment_meets_triangle(const Vec3& a, const Vec3& b, const std::array<Vec3, 3>& t) {
  const int oa = orient3d(t[0], t[1], t[2], a), ob = orient3d(t[0], t[1], t[2], b);
  if (oa * ob > 0) return false;
  if (oa == 0 && ob == 0) {
    const int axis = projection_axis(t[0], t[1], t[2]);
    const P2 t2[3] = {project(t[0], axis), project(t[1], axis), project(t[2], axis)};
    return segment_meets_triangle_2d(project(a, axis), project(b, axis), t2);
  }
  // The line ab crosses the plane between a and b; it passes through the triangle when it passes every edge
  // on the same side (Plücker signs; a zero is on the edge's line).
  const int e0 = orient3d(a, b, t[0], t[1]), e1 = orient3d(a, b, t[1], t[2]), e2 = orient3d(a, b, t[2], t[0]);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

/// Guigue and Devillers, "Fast and robust triangle-triangle overlap test using orientation predicates"
/// (2003): the closed triangles intersect iff, after the vertices are permuted so that p1 and p2 are alone
/// on their sides of the other plane, the intervals of the two triangles on the line of the planes overlap,
/// which two orientation signs decide. Every arithmetic value of the original is an orient3d() sign here.
bool check_min_max(const Vec3& p1, const Vec3& q1, const Vec3& r1, const Vec3& p2, const Vec3& q2, const Vec3& r2) {
  if (orient3d(q2, p2, p1, q1) > 0) return false;
  if (orient3d(r2, p2, r1, p1) > 0) return false;
  return true;
}

/// T1 = (p1, q1, r1) is already permuted so that p1 is alone on its side of T2's plane (or the like with
/// zeros); dp2, dq2, dr2 are the sides of T2's vertices with respect to T1's plane.
bool tri_tri_3d(const Vec3& p1, const Vec3& q1, const Vec3& r1, const Vec3& p2, const Vec3& q2, const Vec3& r2, int dp2,
                int dq2, int dr2, bool& coplanar) {
  if (dp2 > 0) {
    if (dq2 > 0) return check_min_max(p1, r1, q1, r2, p2, q2);
    if (dr2 > 0) return check_min_max(p1, r1, q1, q2, r2, p2);
    return check_min_max(p1, q1, r1, p2, q2, r2);
  }
  if (dp2 < 0) {
    if (dq2 < 0) return check_min_max(p1, q1, r1, r2, p2, q2);
    if (dr2 < 0) return check_min_max(p1, q1, r1, q2, r2, p2);
    return check_min_max(p1, r1, q1, p2, q2, r2);
  }
  if (dq2 < 0) {
    if (dr2 >= 0) return check_min_max(p1, r1, q1, q2, r2, p2);
    return check_min_max(p1, q1, r1, p2, q2, r2);
  }
  if (dq2 > 0) {
    if (dr2 > 0) return check_min_max(p1, r1, q1, p2, q2, r2);
    return check_min_max(p1, q1, r1, q2, r2, p2);
  }
  if (dr2 > 0) return check_min_max(p1, q1, r1, r2, p2, q2);
  if (dr2 < 0) return check_min_max(p1, r1, q1, r2, p2, q2);
  coplanar = true;  // T2 in T1's plane; exact signs put T1 in T2's as well, so the caller sees this first
  return false;
}

/// Closed non-degenerate triangles without shared vertices.
bool triangles_meet(const std::array<Vec3, 3>& t1, const std::array<Vec3, 3>& t2) {
  const Vec3 &p1 = t1[0], &q1 = t1[1], &r1 = t1[2], &p2 = t2[0], &q2 = t2[1], &r2 = t2[2];
  const int dp1 = orient3d(p1, p2, q2, r2), dq1 = orient3d(q1, p2, q2, r2), dr1 = orient3d(r1, p2, q2, r2);
  if (dp1 * dq1 > 0 && dp1 * dr1 > 0) return false;
  const int dp2 = orient3d(p2, p1, q1, r1), dq2 = orient3d(q2, p1, q1, r1), dr2 = orient3d(r2, p1, q1, r1);
  if (dp2 * dq2 > 0 && dp2 * dr2 > 0) return false;

  bool coplanar = false;
  bool meet = false;
  if (dp1 > 0) {
    if (dq1 > 0)
      meet = tri_tri_3d(r1, p1, q1, p2, r2, q2, dp2, dr2, dq2, coplanar);
    else if (dr1 > 0)
      meet = tri_tri_3d(q1, r1, p1, p2, r2, q2, dp2, dr2, dq2, coplanar);
    else
      meet = tri_tri_3d(p1, q1, r1, p2, q2, r2, dp2, dq2, dr2, coplanar);
  } else if (dp1 < 0) {
    if (dq1 < 0)
      meet = tri_tri_3d(r1, p1, q1, p2, q2, r2, dp2, dq2, dr2, coplanar);
    else if (dr1 < 0)
      meet = tri_tri_3d(q1, r1, p1, p2, q2, r2, dp2, dq2, dr2, coplanar);
    else
      meet = tri_tri_3d(p1, q1, r1, p2, r2, q2, dp2, dr2, dq2, coplanar);
  } else {
    if (dq1 < 0) {
      if (dr1 >= 0)
        meet = tri_tri_3d(q1, r1, p1, p2, r2, q2, dp2, dr2, dq2, coplanar);
      else
        meet = tri_tri_3d(p1, q1, r1, p2, q2, r2, dp2, dq2, dr2, coplanar);
    } else if (dq1 > 0) {
      if (dr1 > 0)
        meet = tri_tri_3d(p1, q1, r1, p2, r2, q2, dp2, dr2, dq2, coplanar);
      else
        meet = tri_tri_3d(q1, r1, p1, p2, q2, r2, dp2, dq2, dr2, coplanar);
    } else {
      if (dr1 > 0)
        meet = tri_tri_3d(r1, p1, q1, p2, q2, r2, dp2, dq2, dr2, coplanar);
      else if (dr1 < 0)
        meet = tri_tri_3d(r1, p1, q1, p2, r2, q2, dp2, dr2, dq2, coplanar);
      else
        coplanar = true;
    }
  }
  // T1 lies in T2's plane (so T2 in T1's): project along T2's normal.
  if (coplanar) return coplanar_triangles_meet(t1, t2, projection_axis(p2, q2, r2));
  return meet;
}

// ---- broad phase -----------------------------------------------------------------------------------------------

/// A float box rounded outwards from the double coordinates; lo > hi (empty) overlaps nothing.
struct FloatBox {
  float lo[3], hi[3];
};

constexpr float kFloatInf = std::numeric_limits<float>::infinity();
constexpr FloatBox kEmptyBox = {{kFloatInf, kFloatInf, kFloatInf}, {-kFloatInf, -kFloatInf, -kFloatInf}};

/// The float next to finite f towards -infinity (down) or +infinity (up), by its bits (std::nextafter is a
/// library call, and this runs six times per face).
float float_step(float f, bool up) {
  if (f == 0) return up ? std::numeric_limits<float>::denorm_min() : -std::numeric_limits<float>::denorm_min();
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>((f > 0) == up ? bits + 1 : bits - 1);
}
float round_down(double x) {
  const float f = float(x);
  return double(f) > x ? float_step(f, false) : f;
}
float round_up(double x) {
  const float f = float(x);
  return double(f) < x ? float_step(f, true) : f;
}

FloatBox box_of(const Vec3& a, const Vec3& b, const Vec3& c) {
  FloatBox box;
  for (int k = 0; k < 3; ++k) {
    box.lo[k] = round_down(std::min({a[k], b[k], c[k]}));
    box.hi[k] = round_up(std::max({a[k], b[k], c[k]}));
  }
  return box;
}

bool overlap(const FloatBox& a, const FloatBox& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] && a.lo[2] <= b.hi[2] &&
         b.lo[2] <= a.hi[2];
}

FloatBox merge(const FloatBox& a, const FloatBox& b) {
  FloatBox m;
  for (int k = 0; k < 3; ++k) {
    m.lo[k] = std::min(a.lo[k], b.lo[k]);
    m.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
  return m;
}

/// The faces to test: a triangle list over positions, with the id each face is reported as.
struct FaceSet {
  std::span<const Vec3> positions;
  std::span<const Triangle> triangles;
  std::span<const std::uint32_t> ids;  ///< empty: face i is reported as i

  [[nodiscard]] std::uint32_t size() const { return std::uint32_t(triangles.size()); }
  [[nodiscard]] std::uint32_t id(std::uint32_t i) const { return ids.empty() ? i : ids[i]; }
  [[nodiscard]] std::array<Vec3, 3> corners(std::uint32_t i) const {
    const Triangle& t = triangles[i];
    return {positions[t[0]], positions[t[1]], positions[t[2]]};
  }
};

bool usable(double x) { return std::isfinite(x) && std::abs(x) <= kMaxSelfIntersectionCoordinate; }

/// Throws InputError for an index out of range or an unusable referenced coordinate.
void validate(const FaceSet& faces, const char* what) {
  if (faces.triangles.size() >= std::size_t(kInvalidIndex) - 1)
    throw InputError(std::string(what) + ": more than 2^32 - 2 faces");
  const std::size_t nv = faces.positions.size();
  std::atomic<std::uint32_t> bad_face{kInvalidIndex};
  parallel_for(
      std::uint32_t(0), faces.size(),
      [&](std::uint32_t f) {
        for (std::uint32_t v : faces.triangles[f]) {
          if (v >= nv || !usable(faces.positions[v].x()) || !usable(faces.positions[v].y()) ||
              !usable(faces.positions[v].z())) {
            std::uint32_t cur = bad_face.load();
            while (f < cur && !bad_face.compare_exchange_weak(cur, f)) {
            }
          }
        }
      },
      4096);
  const std::uint32_t f = bad_face.load();
  if (f != kInvalidIndex)
    throw InputError(std::string(what) + ": face " + std::to_string(faces.id(f)) +
                     " has a vertex index out of range or a coordinate that is not finite or beyond "
                     "kMaxSelfIntersectionCoordinate");
}

/// Faces sorted by the Morton code of their centroids ("slots"), in leaves of kLeafSize slots under an
/// implicit complete binary tree: node 1 is the root, node i has children 2i and 2i + 1, and leaf j is node
/// leaves + j. A node covers a contiguous range of slots, so a self-join can skip the subtrees before a slot.
/// Degenerate faces get the empty box: they are never candidates.
struct BoxTree {
  static constexpr std::uint32_t kLeafSize = 8;

  std::uint32_t slots = 0;
  std::uint32_t leaves = 1;  ///< a power of two, at least the number of non-empty leaves
  int depth = 0;             ///< log2(leaves)
  // PodVectors: the parallel loops that fill them are the first to touch their pages.
  PodVector<std::uint32_t> face;  ///< face index (into the FaceSet) of each slot
  PodVector<FloatBox> box;        ///< box of each slot
  PodVector<FloatBox> node;       ///< 2·leaves entries; node[0] unused

  void build(const FaceSet& faces, const PodVector<std::uint8_t>& degenerate) {
    slots = faces.size();
    // Morton codes of the centroids in the box of all face corners.
    struct Bounds {
      Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
      Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
    };
    const Bounds bounds = deterministic_reduce<Bounds>(
        std::uint32_t(0), slots, Bounds{},
        [&](Bounds& acc, std::uint32_t f) {
          for (std::uint32_t v : faces.triangles[f]) {
            acc.lo = acc.lo.cwiseMin(faces.positions[v]);
            acc.hi = acc.hi.cwiseMax(faces.positions[v]);
          }
        },
        [](Bounds a, const Bounds& b) {
          a.lo = a.lo.cwiseMin(b.lo);
          a.hi = a.hi.cwiseMax(b.hi);
          return a;
        });
    // 10 bits per axis: a 30-bit code packed above the face index, so that one 64-bit sort orders by code
    // and breaks ties by index (the same order for every thread count).
    const double kCells = double((1u << 10) - 1);
    Vec3 scale = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const double extent = bounds.hi[k] - bounds.lo[k];
      scale[k] = extent > 0 ? kCells / extent : 0.0;
    }
    // Boxes are computed here, in face order (the input's locality), and gathered into slot order below: a
    // gather in slot order would read three positions per face at random.
    PodVector<std::uint64_t> keys(slots);
    PodVector<FloatBox> face_box(slots);
    parallel_for(
        std::uint32_t(0), slots,
        [&](std::uint32_t f) {
          const Triangle& t = faces.triangles[f];
          const Vec3 &a = faces.positions[t[0]], &b = faces.positions[t[1]], &cc = faces.positions[t[2]];
          face_box[f] = degenerate[f] ? kEmptyBox : box_of(a, b, cc);
          const Vec3 c = (a + b + cc) / 3.0;
          std::uint32_t code = 0;
          for (int k = 0; k < 3; ++k) {
            const double q = std::clamp((c[k] - bounds.lo[k]) * scale[k], 0.0, kCells);
            code |= morton_spread10(std::uint32_t(q)) << k;
          }
          keys[f] = std::uint64_t(code) << 32 | f;
        },
        4096);
    tbb::parallel_sort(keys.begin(), keys.end());

    face.resize(slots);
    box.resize(slots);
    parallel_for(
        std::uint32_t(0), slots,
        [&](std::uint32_t s) {
          const std::uint32_t f = std::uint32_t(keys[s]);
          face[s] = f;
          box[s] = face_box[f];
        },
        4096);
    keys = {};
    face_box = {};

    leaves = std::bit_ceil(std::max<std::uint32_t>(filled_leaves(), 1));
    depth = std::countr_zero(leaves);
    node.resize(2 * std::size_t(leaves));
    node[0] = kEmptyBox;
    parallel_for(
        std::uint32_t(0), leaves,
        [&](std::uint32_t j) {
          FloatBox b = kEmptyBox;
          const std::uint32_t end = slot_end(j);
          for (std::uint32_t s = j * kLeafSize; s < end; ++s) b = merge(b, box[s]);
          node[leaves + j] = b;
        },
        1024);
    for (std::uint32_t level = leaves / 2; level >= 1; level /= 2)
      parallel_for(
          level, 2 * level, [&](std::uint32_t i) { node[i] = merge(node[2 * i], node[2 * i + 1]); }, 4096);
  }

  /// Calls fn(leaf) for every leaf that ends after first_slot and whose box overlaps b, in no particular
  /// order; fn returns false to stop the search. Returns false when stopped.
  template <class Fn>
  bool visit_leaves(const FloatBox& b, std::uint32_t first_slot, Fn&& fn) const {
    if (slots == 0) return true;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 1;
    while (top > 0) {
      const std::uint32_t i = stack[--top];
      if (!overlap(node[i], b)) continue;
      const int level = std::bit_width(i) - 1;
      const int below = depth - level;
      // Node i covers leaves [(i - 2^level) << below, +1 << below), kLeafSize slots each.
      static_assert(kLeafSize == 8, "the shift below is log2(kLeafSize)");
      const std::uint64_t end_slot = (std::uint64_t(i - (1u << level)) + 1) << below << 3;
      if (end_slot <= first_slot) continue;
      if (below == 0) {
        if (!fn(i - leaves)) return false;
      } else {
        stack[top++] = 2 * i + 1;
        stack[top++] = 2 * i;
      }
    }
    return true;
  }

  /// Calls fn(slot) for every slot >= first_slot whose box overlaps b; fn returns false to stop.
  template <class Fn>
  bool query(const FloatBox& b, std::uint32_t first_slot, Fn&& fn) const {
    return visit_leaves(b, first_slot, [&](std::uint32_t leaf) {
      const std::uint32_t begin = std::max(first_slot, leaf * kLeafSize);
      const std::uint32_t end = slot_end(leaf);
      for (std::uint32_t s = begin; s < end; ++s)
        if (overlap(box[s], b) && !fn(s)) return false;
      return true;
    });
  }

  /// The leaves that hold slots: 0 .. filled_leaves() - 1.
  [[nodiscard]] std::uint32_t filled_leaves() const {
    return std::uint32_t((std::uint64_t(slots) + kLeafSize - 1) / kLeafSize);
  }
  /// One past the last slot of leaf j (in 64 bits: (j + 1)·8 may pass 2^32).
  [[nodiscard]] std::uint32_t slot_end(std::uint32_t j) const {
    return std::uint32_t(std::min<std::uint64_t>(slots, (std::uint64_t(j) + 1) * kLeafSize));
  }

  [[nodiscard]] std::size_t memory_bytes() const {
    return face.capacity() * sizeof(std::uint32_t) + box.capacity() * sizeof(FloatBox) +
           node.capacity() * sizeof(FloatBox);
  }
};

PodVector<std::uint8_t> degenerate_flags(const FaceSet& faces) {
  PodVector<std::uint8_t> flags(faces.size());
  parallel_for(
      std::uint32_t(0), faces.size(),
      [&](std::uint32_t f) {
        const std::array<Vec3, 3> c = faces.corners(f);
        flags[f] = is_degenerate_triangle(c[0], c[1], c[2]);
      },
      4096);
  return flags;
}

using IndexPair = std::pair<std::uint32_t, std::uint32_t>;

/// Keeps the `cap` smallest of the pairs (amortised: only when the list has grown to twice that).
void trim(std::vector<IndexPair>& pairs, std::size_t cap, bool force) {
  if (pairs.size() <= cap || (!force && pairs.size() / 2 < std::max<std::size_t>(cap, 4096))) return;
  std::nth_element(pairs.begin(), pairs.begin() + std::ptrdiff_t(cap), pairs.end());
  pairs.resize(cap);
}

SelfIntersections find(const FaceSet& faces, const SelfIntersectionOptions& options) {
  validate(faces, "find_self_intersections");
  const PodVector<std::uint8_t> degenerate = degenerate_flags(faces);
  BoxTree tree;
  tree.build(faces, degenerate);
  const std::size_t cap = options.max_listed_pairs;

  struct Local {
    std::uint64_t count = 0;
    std::vector<IndexPair> pairs;
  };
  tbb::enumerable_thread_specific<Local> locals;
  // A self-join by leaves: each leaf's box is looked up once, and the pairs of slots (s, t), s < t, of the two
  // leaves are tested when their boxes overlap (8 times fewer traversals than one per face).
  parallel_for_chunks(
      std::uint32_t(0), tree.filled_leaves(),
      [&](std::uint32_t leaf_begin, std::uint32_t leaf_end) {
        Local& local = locals.local();
        for (std::uint32_t leaf = leaf_begin; leaf < leaf_end; ++leaf) {
          const std::uint32_t begin = leaf * BoxTree::kLeafSize, end = tree.slot_end(leaf);
          std::array<std::array<Vec3, 3>, BoxTree::kLeafSize> mine;
          for (std::uint32_t s = begin; s < end; ++s) mine[s - begin] = faces.corners(tree.face[s]);
          tree.visit_leaves(tree.node[tree.leaves + leaf], begin, [&](std::uint32_t other) {
            const std::uint32_t other_begin = other * BoxTree::kLeafSize, other_end = tree.slot_end(other);
            for (std::uint32_t s = begin; s < end; ++s) {
              const std::uint32_t f = tree.face[s];
              if (degenerate[f] || !overlap(tree.box[s], tree.node[tree.leaves + other])) continue;
              const Triangle& tf = faces.triangles[f];
              for (std::uint32_t t = std::max(other_begin, s + 1); t < other_end; ++t) {
                if (!overlap(tree.box[s], tree.box[t])) continue;
                const std::uint32_t g = tree.face[t];
                if (!faces_intersect(mine[s - begin], tf, faces.corners(g), faces.triangles[g])) continue;
                ++local.count;
                if (cap > 0) {
                  local.pairs.emplace_back(std::min(f, g), std::max(f, g));
                  trim(local.pairs, cap, false);
                }
              }
            }
            return true;
          });
        }
      },
      32);

  SelfIntersections result;
  std::vector<IndexPair> all;
  for (Local& local : locals) {
    result.intersecting_pairs += local.count;
    trim(local.pairs, cap, true);
    all.insert(all.end(), local.pairs.begin(), local.pairs.end());
    local.pairs = {};
  }
  const std::vector<std::uint32_t> degenerate_faces =
      parallel_filter(std::uint32_t(0), faces.size(), [&](std::uint32_t f) { return degenerate[f] != 0; });
  result.degenerate_faces = degenerate_faces.size();
  for (std::size_t i = 0; i < degenerate_faces.size() && i < cap; ++i)
    all.emplace_back(degenerate_faces[i], degenerate_faces[i]);
  // Ids increase with the face index (the mesh overload lists live faces in order), so index order is id order.
  trim(all, cap, true);
  tbb::parallel_sort(all.begin(), all.end());
  result.pairs.resize(all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    result.pairs[i] = {FaceId(faces.id(all[i].first)), FaceId(faces.id(all[i].second))};
  return result;
}

/// The live faces of a mesh: its corner array itself when nothing is deleted, else a gathered copy.
struct MeshFaces {
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> ids;
  FaceSet set;

  explicit MeshFaces(const Mesh& mesh) {
    set.positions = mesh.positions();
    const auto corners = mesh.corner_vertices();
    if (mesh.num_faces() == mesh.face_capacity()) {
      set.triangles = std::span<const Triangle>(reinterpret_cast<const Triangle*>(corners.data()), corners.size() / 3);
      return;
    }
    ids = parallel_filter(std::uint32_t(0), mesh.face_capacity(),
                          [&](std::uint32_t f) { return !mesh.is_deleted(FaceId(f)); });
    triangles.resize(ids.size());
    parallel_for(
        std::size_t(0), ids.size(),
        [&](std::size_t i) {
          const std::uint32_t* c = &corners[3 * std::size_t(ids[i])];
          triangles[i] = {c[0], c[1], c[2]};
        },
        4096);
    set.triangles = triangles;
    set.ids = ids;
  }
};

}  // namespace

bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int axis = 0; axis < 3; ++axis)
    if (orient2d(project(a, axis), project(b, axis), project(c, axis)) != 0) return false;
  return true;
}

bool is_listed_pair(std::span<const Vec3> positions, const Triangle& a, const Triangle& b, bool same_face) {
  const std::array<Vec3, 3> p{positions[a[0]], positions[a[1]], positions[a[2]]};
  if (is_degenerate_triangle(p[0], p[1], p[2])) return same_face;
  if (same_face) return false;
  const std::array<Vec3, 3> q{positions[b[0]], positions[b[1]], positions[b[2]]};
  return !is_degenerate_triangle(q[0], q[1], q[2]) && faces_intersect(p, a, q, b);
}

bool faces_intersect(const std::array<Vec3, 3>& p, const Triangle& p_ids, const std::array<Vec3, 3>& q,
                     const Triangle& q_ids) {
  int shared = 0, pi = -1, qi = -1;  // the last shared corner, in p and in q
  bool p_shared[3] = {false, false, false};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (p_ids[i] == q_ids[j]) {
        ++shared;
        pi = i;
        qi = j;
        p_shared[i] = true;
      }
  switch (shared) {
    case 0:
      return triangles_meet(p, q);
    case 1: {
      // They meet besides the shared vertex iff the edge of one opposite it meets the other triangle.
      return segment_meets_triangle(q[(qi + 1) % 3], q[(qi + 2) % 3], p) ||
             segment_meets_triangle(p[(pi + 1) % 3], p[(pi + 2) % 3], q);
    }
    case 2: {
      // Shared edge uw, opposite vertices r (of p) and s (of q). Not coplanar: they meet only along uw.
      int ri = 0;
      while (p_shared[ri]) ++ri;
      int si = 0;
      while (q_ids[si] == p_ids[0] || q_ids[si] == p_ids[1] || q_ids[si] == p_ids[2]) ++si;
      const Vec3& u = p[(ri + 1) % 3];
      const Vec3& w = p[(ri + 2) % 3];
      const Vec3& r = p[ri];
      const Vec3& s = q[si];
      if (orient3d(u, w, r, s) != 0) return false;
      const int axis = projection_axis(u, w, r);
      const P2 u2 = project(u, axis), w2 = project(w, axis);
      return orient2d(u2, w2, project(r, axis)) * orient2d(u2, w2, project(s, axis)) > 0;
    }
    default:
      return true;  // the same three vertices: the same triangle
  }
}

SelfIntersections find_self_intersections(const TriangleSoup& soup, const SelfIntersectionOptions& options) {
  return find_self_intersections(soup.positions, soup.triangles, options);
}

SelfIntersections find_self_intersections(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                          const SelfIntersectionOptions& options) {
  FaceSet set;
  set.positions = positions;
  set.triangles = triangles;
  return find(set, options);
}

SelfIntersections find_self_intersections(const Mesh& mesh, const SelfIntersectionOptions& options) {
  const MeshFaces faces(mesh);
  return find(faces.set, options);
}

// ---- SelfIntersectionIndex --------------------------------------------------------------------------------------

struct SelfIntersectionIndex::Impl {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> ids;  ///< empty: identity
  PodVector<std::uint8_t> degenerate;
  BoxTree tree;

  [[nodiscard]] FaceSet set() const { return {positions, triangles, ids}; }

  void build() {
    const FaceSet faces = set();
    validate(faces, "SelfIntersectionIndex");
    degenerate = degenerate_flags(faces);
    tree.build(faces, degenerate);
  }

  /// Calls fn(face id) for each indexed face, not ignored, that the non-degenerate triangle intersects;
  /// fn returns false to stop.
  template <class Fn>
  void search(const std::array<Vec3, 3>& corners, const std::array<VertexId, 3>& vertices,
              std::span<const FaceId> ignored, Fn&& fn) const {
    // A corner is the indexed vertex of its id only at the indexed position; otherwise it gets an id that
    // names no indexed vertex (positions.size() < kInvalidIndex - 3: there are fewer than 2^32 - 2 faces).
    Triangle query_ids;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = vertices[c].idx();
      query_ids[c] = v < positions.size() && positions[v] == corners[c] ? v : kInvalidIndex - std::uint32_t(c);
    }
    const FaceSet faces = set();
    tree.query(box_of(corners[0], corners[1], corners[2]), 0, [&](std::uint32_t slot) {
      const std::uint32_t f = tree.face[slot];
      const FaceId id(faces.id(f));
      if (std::find(ignored.begin(), ignored.end(), id) != ignored.end()) return true;
      if (!faces_intersect(corners, query_ids, faces.corners(f), triangles[f])) return true;
      return fn(id);
    });
  }
};

SelfIntersectionIndex::SelfIntersectionIndex(const TriangleSoup& soup) : impl_(std::make_unique<Impl>()) {
  impl_->positions = soup.positions;
  impl_->triangles = soup.triangles;
  impl_->build();
}

SelfIntersectionIndex::SelfIntersectionIndex(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  const MeshFaces faces(mesh);
  impl_->positions.assign(faces.set.positions.begin(), faces.set.positions.end());
  impl_->triangles.assign(faces.set.triangles.begin(), faces.set.triangles.end());
  impl_->ids.assign(faces.set.ids.begin(), faces.set.ids.end());
  impl_->build();
}

SelfIntersectionIndex::~SelfIntersectionIndex() = default;
SelfIntersectionIndex::SelfIntersectionIndex(SelfIntersectionIndex&&) noexcept = default;
SelfIntersectionIndex& SelfIntersectionIndex::operator=(SelfIntersectionIndex&&) noexcept = default;

std::size_t SelfIntersectionIndex::num_faces() const { return impl_->triangles.size(); }

namespace {

void check_query(const std::array<Vec3, 3>& corners) {
  for (const Vec3& p : corners)
    if (!usable(p.x()) || !usable(p.y()) || !usable(p.z()))
      throw InputError("SelfIntersectionIndex: a corner is not finite or beyond kMaxSelfIntersectionCoordinate");
}

}  // namespace

bool SelfIntersectionIndex::intersects(const std::array<Vec3, 3>& corners, const std::array<VertexId, 3>& vertices,
                                       std::span<const FaceId> ignored) const {
  check_query(corners);
  if (is_degenerate_triangle(corners[0], corners[1], corners[2])) return true;
  bool hit = false;
  impl_->search(corners, vertices, ignored, [&](FaceId) {
    hit = true;
    return false;
  });
  return hit;
}

std::vector<FaceId> SelfIntersectionIndex::intersecting_faces(const std::array<Vec3, 3>& corners,
                                                              const std::array<VertexId, 3>& vertices,
                                                              std::span<const FaceId> ignored) const {
  check_query(corners);
  std::vector<FaceId> out;
  if (is_degenerate_triangle(corners[0], corners[1], corners[2])) return out;
  impl_->search(corners, vertices, ignored, [&](FaceId f) {
    out.push_back(f);
    return true;
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t SelfIntersectionIndex::memory_bytes() const {
  return impl_->positions.capacity() * sizeof(Vec3) + impl_->triangles.capacity() * sizeof(Triangle) +
         impl_->ids.capacity() * sizeof(std::uint32_t) + impl_->degenerate.capacity() + impl_->tree.memory_bytes();
}

}  // namespace evenmesh
