#include "engine/geometry/self_intersection.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/mesh/mesh.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

namespace evenmesh {
namespace {

using Rng = std::mt19937_64;

// ---- an exact reference on integer coordinates -------------------------------------------------------------
// Independent of the engine's predicates and of Guigue–Devillers: closed triangles meet iff an edge of one
// meets the other (the boundary of a non-empty intersection lies on edges), decided with exact int64
// determinants. "Away from a shared vertex v" is decided on the edge shortened by 1/K at v, with every
// coordinate scaled by K so that it stays integral: with coordinates in 0..3 an intersection along an edge
// from v is longer than 1/K of it.

using I3 = std::array<std::int64_t, 3>;
constexpr std::int64_t kScale = 10000;

std::int64_t det3(const I3& a, const I3& b, const I3& c, const I3& d) {
  const std::int64_t ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
  const std::int64_t bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
  const std::int64_t cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

int sgn(std::int64_t x) { return (x > 0) - (x < 0); }

std::int64_t det2(const I3& a, const I3& b, const I3& c, int i, int j) {
  return (a[i] - c[i]) * (b[j] - c[j]) - (a[j] - c[j]) * (b[i] - c[i]);
}

bool exact_degenerate(const I3& a, const I3& b, const I3& c) {
  return det2(a, b, c, 0, 1) == 0 && det2(a, b, c, 1, 2) == 0 && det2(a, b, c, 2, 0) == 0;
}

/// Closed segment pq against closed non-degenerate triangle t, exactly.
bool exact_segment_triangle(const I3& p, const I3& q, const std::array<I3, 3>& t) {
  const int op = sgn(det3(t[0], t[1], t[2], p)), oq = sgn(det3(t[0], t[1], t[2], q));
  if (op * oq > 0) return false;
  if (op == 0 && oq == 0) {
    // Coplanar: project on the plane where the triangle has the largest area.
    int best = 0;
    std::int64_t area = 0;
    for (int k = 0; k < 3; ++k) {
      const std::int64_t a = std::abs(det2(t[0], t[1], t[2], (k + 1) % 3, (k + 2) % 3));
      if (a > area) {
        area = a;
        best = k;
      }
    }
    const int i = (best + 1) % 3, j = (best + 2) % 3;
    const auto inside = [&](const I3& x) {
      const int s0 = sgn(det2(t[0], t[1], x, i, j)), s1 = sgn(det2(t[1], t[2], x, i, j)),
                s2 = sgn(det2(t[2], t[0], x, i, j));
      return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
    };
    if (inside(p) || inside(q)) return true;
    const auto on = [&](const I3& a, const I3& b, const I3& x) {
      return std::min(a[i], b[i]) <= x[i] && x[i] <= std::max(a[i], b[i]) && std::min(a[j], b[j]) <= x[j] &&
             x[j] <= std::max(a[j], b[j]);
    };
    for (int e = 0; e < 3; ++e) {
      const I3 &a = t[e], &b = t[(e + 1) % 3];
      const int o1 = sgn(det2(p, q, a, i, j)), o2 = sgn(det2(p, q, b, i, j)), o3 = sgn(det2(a, b, p, i, j)),
                o4 = sgn(det2(a, b, q, i, j));
      if (o1 * o2 < 0 && o3 * o4 < 0) return true;
      if ((o1 == 0 && on(p, q, a)) || (o2 == 0 && on(p, q, b)) || (o3 == 0 && on(a, b, p)) || (o4 == 0 && on(a, b, q)))
        return true;
    }
    return false;
  }
  const int e0 = sgn(det3(p, q, t[0], t[1])), e1 = sgn(det3(p, q, t[1], t[2])), e2 = sgn(det3(p, q, t[2], t[0]));
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

I3 scaled(const I3& a) { return {a[0] * kScale, a[1] * kScale, a[2] * kScale}; }

/// The point 1/K of the way from v to a, in scaled coordinates.
I3 near_start(const I3& v, const I3& a) {
  return {v[0] * (kScale - 1) + a[0], v[1] * (kScale - 1) + a[1], v[2] * (kScale - 1) + a[2]};
}

/// Whether the closed triangles p and q, with the corners named in `shared_p` (indices into p) shared with q,
/// meet anywhere but on the shared part: every edge of each is tested against the other, shortened at each
/// shared end.
bool exact_meet_beyond(const std::array<I3, 3>& p, const std::array<bool, 3>& p_shared, const std::array<I3, 3>& q,
                       const std::array<bool, 3>& q_shared) {
  const std::array<I3, 3> ps = {scaled(p[0]), scaled(p[1]), scaled(p[2])};
  const std::array<I3, 3> qs = {scaled(q[0]), scaled(q[1]), scaled(q[2])};
  const auto edges_meet = [&](const std::array<I3, 3>& a, const std::array<I3, 3>& as,
                              const std::array<bool, 3>& a_shared, const std::array<I3, 3>& other) {
    for (int e = 0; e < 3; ++e) {
      const int i = e, j = (e + 1) % 3;
      if (a_shared[i] && a_shared[j]) continue;  // the shared edge itself
      const I3 s = a_shared[i] ? near_start(a[i], a[j]) : as[i];
      const I3 t = a_shared[j] ? near_start(a[j], a[i]) : as[j];
      if (exact_segment_triangle(s, t, other)) return true;
    }
    return false;
  };
  return edges_meet(p, ps, p_shared, qs) || edges_meet(q, qs, q_shared, ps);
}

Vec3 to_vec(const I3& a) { return Vec3(double(a[0]), double(a[1]), double(a[2])); }
std::array<Vec3, 3> to_vecs(const std::array<I3, 3>& t) { return {to_vec(t[0]), to_vec(t[1]), to_vec(t[2])}; }

I3 random_point(Rng& rng, int max) {
  std::uniform_int_distribution<int> d(0, max);
  return {d(rng), d(rng), d(rng)};
}

std::array<I3, 3> random_triangle(Rng& rng, int max) {
  while (true) {
    const std::array<I3, 3> t = {random_point(rng, max), random_point(rng, max), random_point(rng, max)};
    if (!exact_degenerate(t[0], t[1], t[2])) return t;
  }
}

// ---- brute force -------------------------------------------------------------------------------------------

std::array<Vec3, 3> corners(const TriangleSoup& s, std::size_t f) {
  const Triangle& t = s.triangles[f];
  return {s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]};
}

/// Every pair, O(n²), with the engine's pair rule (smaller index first) and degenerate rule.
std::vector<FacePair> brute_force_pairs(const TriangleSoup& s) {
  std::vector<FacePair> pairs;
  const std::size_t n = s.triangles.size();
  std::vector<bool> degenerate(n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto c = corners(s, f);
    degenerate[f] = is_degenerate_triangle(c[0], c[1], c[2]);
    if (degenerate[f]) pairs.push_back({FaceId(std::uint32_t(f)), FaceId(std::uint32_t(f))});
  }
  for (std::size_t f = 0; f < n; ++f) {
    if (degenerate[f]) continue;
    const auto cf = corners(s, f);
    for (std::size_t g = f + 1; g < n; ++g)
      if (!degenerate[g] && faces_intersect(cf, s.triangles[f], corners(s, g), s.triangles[g]))
        pairs.push_back({FaceId(std::uint32_t(f)), FaceId(std::uint32_t(g))});
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

void expect_matches_brute_force(const TriangleSoup& s, const char* what) {
  const std::vector<FacePair> expected = brute_force_pairs(s);
  const SelfIntersections found = find_self_intersections(s);
  EXPECT_EQ(found.count(), expected.size()) << what;
  EXPECT_EQ(found.pairs, expected) << what;
  EXPECT_FALSE(found.truncated()) << what;
  std::uint64_t degenerate = 0;
  for (const FacePair& p : expected) degenerate += p.first == p.second;
  EXPECT_EQ(found.degenerate_faces, degenerate) << what;
}

/// Appends b to a (b's indices shifted), returns the index of b's first triangle.
std::size_t append(TriangleSoup& a, const TriangleSoup& b) {
  const std::uint32_t offset = std::uint32_t(a.positions.size());
  const std::size_t first = a.triangles.size();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return first;
}

TriangleSoup translated(TriangleSoup s, const Vec3& d) {
  for (Vec3& p : s.positions) p += d;
  return s;
}

/// An axis-aligned box, 8 vertices and 12 outward triangles; the side x = hi is split along (y0, z0)-(y1, z1).
TriangleSoup box(const Vec3& lo, const Vec3& hi) {
  TriangleSoup s;
  for (int i = 0; i < 8; ++i)
    s.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // Each side as a counter-clockwise quad seen from outside, cut along its first diagonal.
  const int quads[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  for (const auto& q : quads) {
    s.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    s.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return s;
}

/// The surface of [0, n]^3 cut into unit squares, two triangles each, vertices shared: closed, with many
/// coplanar neighbours across edges and vertices. Rotated by `rotation` (then no flat side is exactly planar
/// in floating point).
TriangleSoup subdivided_cube(int n, const Eigen::Matrix3d& rotation) {
  TriangleSoup s;
  std::map<std::array<int, 3>, std::uint32_t> index;
  const auto vertex = [&](std::array<int, 3> p) {
    const auto [it, added] = index.emplace(p, std::uint32_t(s.positions.size()));
    if (added) s.positions.push_back(rotation * Vec3(p[0], p[1], p[2]));
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          const auto at = [&](int a, int b) {
            std::array<int, 3> p{};
            p[axis] = side * n;
            p[u] = a;
            p[v] = b;
            return vertex(p);
          };
          const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          if (side == 1) {
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
          } else {
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
          }
        }
  return s;
}

Eigen::Matrix3d some_rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX()))
      .toRotationMatrix();
}

/// Random small triangles in the unit cube: a third free, a third on an edge of an earlier one (shared
/// edges, some folded over), a third on a vertex of an earlier one (shared vertices).
TriangleSoup random_soup(std::size_t faces, double size, Rng& rng) {
  std::uniform_real_distribution<double> u(0, 1), d(-size, size);
  TriangleSoup s;
  const auto add = [&](const Vec3& p) {
    s.positions.push_back(p);
    return std::uint32_t(s.positions.size() - 1);
  };
  for (std::size_t f = 0; f < faces; ++f) {
    const Triangle* earlier =
        s.triangles.empty() ? nullptr
                            : &s.triangles[std::uniform_int_distribution<std::size_t>(0, s.triangles.size() - 1)(rng)];
    if (earlier && f % 3 == 1) {
      const std::uint32_t a = (*earlier)[0], b = (*earlier)[1];
      s.triangles.push_back({b, a, add(0.5 * (s.positions[a] + s.positions[b]) + Vec3(d(rng), d(rng), d(rng)))});
    } else if (earlier && f % 3 == 2) {
      const std::uint32_t a = (*earlier)[f % 2];
      const Vec3 pa = s.positions[a];
      const std::uint32_t b = add(pa + Vec3(d(rng), d(rng), d(rng)));
      s.triangles.push_back({a, b, add(pa + Vec3(d(rng), d(rng), d(rng)))});
    } else {
      const Vec3 c(u(rng), u(rng), u(rng));
      const std::uint32_t a = add(c + Vec3(d(rng), d(rng), d(rng)));
      const std::uint32_t b = add(c + Vec3(d(rng), d(rng), d(rng)));
      s.triangles.push_back({a, b, add(c + Vec3(d(rng), d(rng), d(rng)))});
    }
  }
  return s;
}

/// Positions and the corners of every face slot (deleted ones included) of a mesh.
TriangleSoup soup_of(const Mesh& mesh) {
  TriangleSoup s;
  s.positions.assign(mesh.positions().begin(), mesh.positions().end());
  const auto c = mesh.corner_vertices();
  for (std::size_t f = 0; f < c.size() / 3; ++f) s.triangles.push_back({c[3 * f], c[3 * f + 1], c[3 * f + 2]});
  return s;
}

// ---- the pair rule against the exact reference ----------------------------------------------------------------

TEST(FacesIntersect, DisjointIdsMatchTheExactReferenceOnIntegerTriangles) {
  // Coordinates 0..3: coplanar, touching and collinear configurations are common, and every determinant the
  // engine evaluates is exact in double precision, so its signs are the exact ones.
  Rng rng(1);
  int meets = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const auto p = random_triangle(rng, 3), q = random_triangle(rng, 3);
    const bool expected = exact_meet_beyond(p, {false, false, false}, q, {false, false, false});
    meets += expected;
    ASSERT_EQ(faces_intersect(to_vecs(p), {0, 1, 2}, to_vecs(q), {3, 4, 5}), expected) << "trial " << trial;
    ASSERT_EQ(faces_intersect(to_vecs(q), {3, 4, 5}, to_vecs(p), {0, 1, 2}), expected) << "trial " << trial;
  }
  EXPECT_GT(meets, 10000);
  EXPECT_LT(meets, 90000);
}

TEST(FacesIntersect, ASharedVertexMatchesTheExactReference) {
  Rng rng(2);
  int meets = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    std::array<I3, 3> p = random_triangle(rng, 3), q;
    std::uniform_int_distribution<int> corner(0, 2);
    const int pi = corner(rng), qi = corner(rng);
    do {
      q = random_triangle(rng, 3);
      q[qi] = p[pi];
    } while (exact_degenerate(q[0], q[1], q[2]) || q[(qi + 1) % 3] == p[(pi + 1) % 3] ||
             q[(qi + 1) % 3] == p[(pi + 2) % 3] || q[(qi + 2) % 3] == p[(pi + 1) % 3] ||
             q[(qi + 2) % 3] == p[(pi + 2) % 3]);
    Triangle p_ids = {0, 1, 2}, q_ids = {3, 4, 5};
    q_ids[qi] = p_ids[pi];
    std::array<bool, 3> p_shared{}, q_shared{};
    p_shared[pi] = q_shared[qi] = true;
    const bool expected = exact_meet_beyond(p, p_shared, q, q_shared);
    meets += expected;
    ASSERT_EQ(faces_intersect(to_vecs(p), p_ids, to_vecs(q), q_ids), expected) << "trial " << trial;
    ASSERT_EQ(faces_intersect(to_vecs(q), q_ids, to_vecs(p), p_ids), expected) << "trial " << trial;
  }
  EXPECT_GT(meets, 2000);
}

TEST(FacesIntersect, ASharedEdgeMatchesTheExactReference) {
  Rng rng(3);
  int meets = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    // A small range makes coplanar folds frequent.
    const std::array<I3, 3> p = random_triangle(rng, 2);
    std::array<I3, 3> q;
    do {
      q = {p[1], p[0], random_point(rng, 2)};
    } while (exact_degenerate(q[0], q[1], q[2]) || q[2] == p[2]);
    const bool expected = exact_meet_beyond(p, {true, true, false}, q, {true, true, false});
    meets += expected;
    ASSERT_EQ(faces_intersect(to_vecs(p), {0, 1, 2}, to_vecs(q), {1, 0, 3}), expected) << "trial " << trial;
    ASSERT_EQ(faces_intersect(to_vecs(q), {1, 0, 3}, to_vecs(p), {0, 1, 2}), expected) << "trial " << trial;
  }
  EXPECT_GT(meets, 500);
}

TEST(FacesIntersect, DegeneracyMatchesTheExactReference) {
  Rng rng(4);
  int degenerate = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const I3 a = random_point(rng, 2), b = random_point(rng, 2), c = random_point(rng, 2);
    const bool expected = exact_degenerate(a, b, c);
    degenerate += expected;
    ASSERT_EQ(is_degenerate_triangle(to_vec(a), to_vec(b), to_vec(c)), expected);
  }
  EXPECT_GT(degenerate, 1000);
  // Exactly collinear away from the axes, two coincident corners, and slivers that are not degenerate (one
  // only by a unit in the last place).
  EXPECT_TRUE(is_degenerate_triangle(Vec3(0.1, 0.3, 0.7), Vec3(0.2, 0.6, 1.4), Vec3(0.4, 1.2, 2.8)));
  EXPECT_TRUE(is_degenerate_triangle(Vec3(1e6, 1e6, 1e6), Vec3(1e6, 1e6, 1e6), Vec3(1e6 + 1, 0, 0)));
  EXPECT_FALSE(is_degenerate_triangle(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-9, 0)));
  EXPECT_FALSE(
      is_degenerate_triangle(Vec3(0.1, 0.3, 0.7), Vec3(0.2, 0.6, 1.4), Vec3(0.4, 1.2, std::nextafter(2.8, 3.0))));
}

__extension__ typedef __int128 Int128;  // a GCC/Clang extension, fine in a test

/// Exact determinants of lattice points by 128-bit integers.
int exact_orient3d(const std::array<std::int64_t, 3>& a, const std::array<std::int64_t, 3>& b,
                   const std::array<std::int64_t, 3>& c, const std::array<std::int64_t, 3>& d) {
  using W = Int128;
  const W ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
  const W bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
  const W cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
  const W det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  return (det > 0) - (det < 0);
}

TEST(Predicates, OrientationSignsAreExactWhereDoublesCannotTell) {
  // Points with 40-bit integer coordinates (as doubles, times a power of two so that the fractions are
  // awkward), the fourth nearly coplanar with the first three: the double-precision determinant is mostly
  // noise, the exact stage must decide. The reference is the 128-bit integer determinant.
  Rng rng(8);
  std::uniform_int_distribution<std::int64_t> coordinate(-(std::int64_t(1) << 39), std::int64_t(1) << 39);
  std::uniform_int_distribution<std::int64_t> jitter(-2, 2);
  const double unit = std::ldexp(1.0, -37);
  const auto vec = [&](const std::array<std::int64_t, 3>& p) {
    return Vec3(double(p[0]) * unit, double(p[1]) * unit, double(p[2]) * unit);
  };
  int zero = 0, positive = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<std::int64_t, 3> a, b, c, d;
    for (auto* p : {&a, &b, &c})
      for (auto& x : *p) x = coordinate(rng);
    // d = a + (b - a)·s + (c - a)·t for small integer s, t, plus a tiny jitter: nearly (or exactly) coplanar,
    // but far from a, b and c, so that the determinant is huge before cancellation.
    const std::int64_t s = trial % 3 - 1, t = trial % 5 - 2;
    for (int k = 0; k < 3; ++k) d[k] = a[k] + (b[k] - a[k]) * s + (c[k] - a[k]) * t + (trial % 2 ? jitter(rng) : 0);
    // Keep every coordinate within 2^41 so that the products fit in 128 bits.
    bool fits = true;
    for (std::int64_t x : d) fits &= std::abs(x) < (std::int64_t(1) << 41);
    if (!fits) continue;
    const int expected = exact_orient3d(a, b, c, d);
    zero += expected == 0;
    positive += expected > 0;
    ASSERT_EQ(detail::orient3d(vec(a), vec(b), vec(c), vec(d)), expected) << trial;
    ASSERT_EQ(detail::orient3d_exact(vec(a), vec(b), vec(c), vec(d)), expected) << trial;
    ASSERT_EQ(detail::orient3d(vec(b), vec(a), vec(c), vec(d)), -expected) << trial;
  }
  EXPECT_GT(zero, 1000);
  EXPECT_GT(positive, 1000);
  // orient2d on the xy projections of collinear-ish triples.
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<std::int64_t, 2> a, b, c;
    for (auto& x : a) x = coordinate(rng);
    for (auto& x : b) x = coordinate(rng);
    const std::int64_t s = trial % 7 - 3;
    for (int k = 0; k < 2; ++k) c[k] = a[k] + (b[k] - a[k]) * s + (trial % 2 ? jitter(rng) : 0);
    const Int128 det = Int128(a[0] - c[0]) * (b[1] - c[1]) - Int128(a[1] - c[1]) * (b[0] - c[0]);
    const int expected = (det > 0) - (det < 0);
    const auto x = [&](std::int64_t v) { return double(v) * unit; };
    ASSERT_EQ(detail::orient2d(x(a[0]), x(a[1]), x(b[0]), x(b[1]), x(c[0]), x(c[1])), expected) << trial;
    ASSERT_EQ(detail::orient2d_exact(x(a[0]), x(a[1]), x(b[0]), x(b[1]), x(c[0]), x(c[1])), expected) << trial;
  }
  // Coordinates of very different magnitudes, whose differences are not exact in double precision: the exact
  // stage then works from the coordinates themselves. Points (x, y, x) lie in the plane z = x; a fourth point
  // at z = x ± one unit in the last place is above or below it, and a shear (z' = z - x, determinant 1) gives
  // sign det[a-d; b-d; c-d] = -sign(d_z - d_x) · sign orient2d(a, b, c) of the xy projections.
  std::uniform_real_distribution<double> exponent(-8, 8), unit_interval(-1, 1);
  const auto spread = [&] { return std::copysign(std::pow(10.0, exponent(rng)), unit_interval(rng)); };
  int inexact = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    Vec3 p[4];
    for (Vec3& q : p) {
      const double x = spread();
      q = Vec3(x, spread(), x);
    }
    const int flat = detail::orient2d(p[0].x(), p[0].y(), p[1].x(), p[1].y(), p[2].x(), p[2].y());
    if (flat == 0) continue;
    inexact += (p[0].x() - p[3].x()) + p[3].x() != p[0].x();
    EXPECT_EQ(detail::orient3d(p[0], p[1], p[2], p[3]), 0) << trial;
    EXPECT_EQ(detail::orient3d_exact(p[0], p[1], p[2], p[3]), 0) << trial;
    const double up = trial % 2 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
    p[3].z() = std::nextafter(p[3].x(), up);
    const int expected = -(p[3].z() > p[3].x() ? 1 : -1) * flat;
    EXPECT_EQ(detail::orient3d(p[0], p[1], p[2], p[3]), expected) << trial;
    EXPECT_EQ(detail::orient3d_exact(p[0], p[1], p[2], p[3]), expected) << trial;
    // The same in the plane: (a, a) and (b, b) on the line y = x, (t, t ± ulp) beside it.
    const double a = spread(), b = spread(), t = spread();
    if (a == b) continue;
    const double beside = std::nextafter(t, up);
    const int side = (b > a ? 1 : -1) * (beside > t ? 1 : -1);
    EXPECT_EQ(detail::orient2d(a, a, b, b, t, t), 0) << trial;
    EXPECT_EQ(detail::orient2d(a, a, b, b, t, beside), side) << trial;
    EXPECT_EQ(detail::orient2d_exact(a, a, b, b, t, beside), side) << trial;
  }
  EXPECT_GT(inexact, 1000);
  // Extremes of the range: denormal-free tiny values and the largest allowed coordinates.
  const double big = kMaxSelfIntersectionCoordinate;
  EXPECT_EQ(detail::orient3d_exact(Vec3(big, 0, 0), Vec3(0, big, 0), Vec3(0, 0, big), Vec3(0, 0, 0)),
            detail::orient3d(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, 0)));
  EXPECT_EQ(detail::orient3d(Vec3(1e-90, 0, 0), Vec3(0, 1e-90, 0), Vec3(0, 0, 1e-90), Vec3(0, 0, 0)),
            detail::orient3d(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, 0)));
}

TEST(FacesIntersect, HandPickedSharedCases) {
  const auto t = [](Vec3 a, Vec3 b, Vec3 c) { return std::array<Vec3, 3>{a, b, c}; };
  // Shared edge (0,0,0)-(1,0,0).
  const auto base = t({0, 0, 0}, {1, 0, 0}, {0.5, 1, 0});
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {0.5, -1, 0}), {1, 0, 3}))
      << "a flat adjacent pair";
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {0.5, -1, 0.3}), {1, 0, 3}))
      << "a bent adjacent pair";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {0.3, 0.2, 0}), {1, 0, 3}))
      << "folded over, inside";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {3, 5, 0}), {1, 0, 3}))
      << "folded over, beyond the other triangle";
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {0.3, 0.2, 1e-9}), {1, 0, 3}))
      << "almost folded: only the shared edge in common (CGAL's rule)";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, base, {0, 1, 2})) << "the same triangle twice";
  // Shared vertex (0,0,0).
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({0, 0, 0}, {-1, 0.2, 0}, {-1, -1, 0}), {0, 3, 4}))
      << "coplanar, apart";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({0, 0, 0}, {0.6, 0.2, 0}, {0.8, 0.1, 0}), {0, 3, 4}))
      << "coplanar, inside";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({0, 0, 0}, {0.5, 0, 0}, {0.5, -1, 0}), {0, 3, 4}))
      << "coplanar, along an edge";
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({0, 0, 0}, {0.5, -1, 0.2}, {-1, -1, 1}), {0, 3, 4}))
      << "a fan neighbour";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({0, 0, 0}, {0.6, 0.3, 1}, {0.6, 0.3, -1}), {0, 3, 4}))
      << "through the other triangle";
  // No shared id: touching counts, including at a duplicated vertex.
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({1, 0, 0}, {0, 0, 0}, {0.5, -1, 0.3}), {5, 6, 7}))
      << "an edge duplicated under other ids";
  EXPECT_TRUE(faces_intersect(base, {0, 1, 2}, t({0.5, 1, 0}, {2, 2, 2}, {2, 2, 3}), {5, 6, 7}))
      << "a vertex duplicated under another id";
  EXPECT_FALSE(faces_intersect(base, {0, 1, 2}, t({0.5, 1, 1e-9}, {2, 2, 2}, {2, 2, 3}), {5, 6, 7}))
      << "almost touching";
}

// ---- whole surfaces --------------------------------------------------------------------------------------------

TEST(SelfIntersections, ClosedSurfacesHaveNone) {
  EXPECT_EQ(find_self_intersections(test::icosphere(4)).count(), 0u);
  EXPECT_EQ(find_self_intersections(test::torus(60, 30)).count(), 0u);
  EXPECT_EQ(find_self_intersections(box(Vec3(0, 0, 0), Vec3(1, 2, 3))).count(), 0u);
  EXPECT_EQ(find_self_intersections(subdivided_cube(12, Eigen::Matrix3d::Identity())).count(), 0u);
  // Rotated, its flat sides are planar only up to rounding: the error bounds must keep them apart.
  EXPECT_EQ(find_self_intersections(subdivided_cube(12, some_rotation())).count(), 0u);
  EXPECT_EQ(find_self_intersections(test::make_mesh(test::icosphere(3))).count(), 0u);
  EXPECT_EQ(find_self_intersections(test::grid(20, 20)).count(), 0u);
  EXPECT_EQ(find_self_intersections(TriangleSoup{}).count(), 0u);
}

TEST(SelfIntersections, ABoxThroughTheSideOfAnotherGivesItsEightSideTriangles) {
  // Box B pokes through side x = 2 of box A, inside A's triangle on the y < z side of that side's diagonal.
  TriangleSoup s = box(Vec3(0, 0, 0), Vec3(2, 2, 2));
  const std::size_t b_first = append(s, box(Vec3(1, 0.2, 1.2), Vec3(3, 0.6, 1.6)));
  const SelfIntersections found = find_self_intersections(s);
  // A's side x = 2 is its triangles 0 and 1; triangle 1 is (y0, z0), (y1, z1), (y0, z1): the y < z half.
  // B's sides x = 1 and x = 3 (its triangles 0..3) stay inside and outside A.
  std::vector<FacePair> expected;
  for (std::size_t f = b_first + 4; f < b_first + 12; ++f) expected.push_back({FaceId(1), FaceId(std::uint32_t(f))});
  EXPECT_EQ(found.intersecting_pairs, 8u);
  EXPECT_EQ(found.pairs, expected);
  expect_matches_brute_force(s, "two boxes");
}

TEST(SelfIntersections, InterpenetratingSpheresPairOnlyAcrossTheSpheres) {
  TriangleSoup s = test::icosphere(3);
  const std::uint32_t b_first = std::uint32_t(append(s, translated(test::icosphere(3, 0.8), Vec3(1.2, 0.1, 0.05))));
  const SelfIntersections found = find_self_intersections(s);
  EXPECT_GT(found.count(), 50u);
  for (const FacePair& p : found.pairs) {
    EXPECT_LT(p.first.idx(), b_first);
    EXPECT_GE(p.second.idx(), b_first);
  }
  expect_matches_brute_force(s, "two spheres");
}

TEST(SelfIntersections, RandomSoupsMatchBruteForce) {
  Rng rng(5);
  for (int round = 0; round < 4; ++round) {
    const TriangleSoup s = random_soup(1500, 0.03 + 0.03 * round, rng);
    expect_matches_brute_force(s, "random soup");
  }
  // Integer coordinates on a small lattice: coplanar overlaps, touching, duplicates and degenerate faces.
  for (int round = 0; round < 2; ++round) {
    TriangleSoup s;
    std::uniform_int_distribution<int> d(0, 5);
    for (int i = 0; i < 120; ++i) s.positions.emplace_back(d(rng), d(rng), d(rng) * 0.5);
    std::uniform_int_distribution<std::uint32_t> pick(0, 119);
    for (int f = 0; f < 600; ++f) s.triangles.push_back({pick(rng), pick(rng), pick(rng)});
    expect_matches_brute_force(s, "lattice soup");
  }
}

TEST(SelfIntersections, AFoldedMeshMatchesBruteForceWithMeshIds) {
  // A sphere with one vertex pulled through to the far side, and a torus with a band of vertices pushed in.
  TriangleSoup s = test::icosphere(3);
  s.positions[0] = -1.3 * s.positions[0];
  TriangleSoup t = test::torus(40, 20);
  for (std::size_t i = 0; i < 20; ++i) {
    // The cross-section ring u = 0 turned inside out through the tube's centre line.
    const Vec3 centre(2.0, 0, 0);
    t.positions[i] = centre - 1.5 * (t.positions[i] - centre);
  }
  for (const TriangleSoup* soup : {&s, &t}) {
    const Mesh mesh = test::make_mesh(*soup);
    const std::vector<FacePair> expected = brute_force_pairs(soup_of(mesh));
    ASSERT_GT(expected.size(), 0u);
    EXPECT_EQ(find_self_intersections(mesh).pairs, expected);
  }
  // Tombstones: deleted faces are left out and the others keep their FaceIds.
  Mesh mesh = test::make_mesh(s);
  const std::vector<FacePair> all = brute_force_pairs(soup_of(mesh));
  const FaceId dropped = all.front().first;
  mesh.mark_deleted(dropped);
  mesh.account_deleted(0, 1);
  std::vector<FacePair> expected;
  for (const FacePair& p : all)
    if (p.first != dropped && p.second != dropped) expected.push_back(p);
  const SelfIntersections found = find_self_intersections(mesh);
  EXPECT_EQ(found.pairs, expected);
  EXPECT_EQ(found.count(), expected.size());
}

TEST(SelfIntersections, DegenerateFacesAreReportedOnceAndPairedWithNothing) {
  TriangleSoup s = test::grid(2, 1);  // 4 triangles in z = 0
  s.positions.emplace_back(0.5, 0.5, 0);
  s.positions.emplace_back(1.5, 0.5, 0);
  const std::uint32_t a = std::uint32_t(s.positions.size() - 2), b = a + 1;
  s.triangles.push_back({a, b, a});  // a repeated index: crosses the grid, but takes part in no pair test
  s.triangles.push_back({0, 1, 2});  // collinear corners of the grid's first row
  const SelfIntersections found = find_self_intersections(s);
  EXPECT_EQ(found.degenerate_faces, 2u);
  EXPECT_EQ(found.intersecting_pairs, 0u);
  EXPECT_EQ(found.count(), 2u);
  const std::vector<FacePair> expected = {{FaceId(4), FaceId(4)}, {FaceId(5), FaceId(5)}};
  EXPECT_EQ(found.pairs, expected);
}

// is_listed_pair() decides one pair as find_self_intersections() does: on the lattice soups (coplanar
// overlaps, touching, shared corners, degenerate faces) every pair of faces gets the same answer as the
// listing, which is what lets a stage check afterwards, pair by pair, whether a pair was there before.
TEST(SelfIntersections, OnePairIsDecidedAsTheListingDecidesIt) {
  Rng rng(11);
  TriangleSoup s;
  std::uniform_int_distribution<int> d(0, 4);
  for (int i = 0; i < 40; ++i) s.positions.emplace_back(d(rng), d(rng), d(rng) * 0.5);
  std::uniform_int_distribution<std::uint32_t> pick(0, 39);
  for (int f = 0; f < 150; ++f) s.triangles.push_back({pick(rng), pick(rng), pick(rng)});
  const SelfIntersections found = find_self_intersections(s);
  ASSERT_GT(found.intersecting_pairs, 0u);
  ASSERT_GT(found.degenerate_faces, 0u);
  std::size_t listed = 0;
  for (std::uint32_t f = 0; f < s.triangles.size(); ++f)
    for (std::uint32_t g = f; g < s.triangles.size(); ++g) {
      const FacePair pair{FaceId(f), FaceId(g)};
      const bool in_list = std::binary_search(found.pairs.begin(), found.pairs.end(), pair);
      ASSERT_EQ(is_listed_pair(s.positions, s.triangles[f], s.triangles[g], f == g), in_list) << f << " " << g;
      listed += in_list;
    }
  EXPECT_EQ(listed, found.count());
}

TEST(SelfIntersections, TheListIsCappedAndTheCountStaysExact) {
  TriangleSoup s = test::icosphere(3);
  append(s, translated(test::icosphere(3, 0.8), Vec3(1.2, 0.1, 0.05)));
  s.triangles.push_back({5, 5, 7});  // a degenerate face
  const SelfIntersections all = find_self_intersections(s);
  ASSERT_GT(all.pairs.size(), 20u);
  for (std::size_t cap : {std::size_t(0), std::size_t(1), std::size_t(7), all.pairs.size() - 1}) {
    SelfIntersectionOptions options;
    options.max_listed_pairs = cap;
    const SelfIntersections capped = find_self_intersections(s, options);
    EXPECT_EQ(capped.count(), all.count());
    EXPECT_EQ(capped.degenerate_faces, 1u);
    EXPECT_TRUE(capped.truncated());
    EXPECT_EQ(capped.pairs, std::vector<FacePair>(all.pairs.begin(), all.pairs.begin() + std::ptrdiff_t(cap)));
  }
}

TEST(SelfIntersections, TheResultIsTheSameForEveryThreadCount) {
  Rng rng(6);
  TriangleSoup s = random_soup(30000, 0.01, rng);
  append(s, test::icosphere(4, 0.4));
  append(s, translated(test::icosphere(4, 0.3), Vec3(0.3, 0.2, 0.1)));
  SelfIntersectionOptions options;
  options.max_listed_pairs = 500;
  const SelfIntersections serial = run_with_threads(1, [&] { return find_self_intersections(s); });
  const SelfIntersections capped = run_with_threads(1, [&] { return find_self_intersections(s, options); });
  ASSERT_GT(serial.count(), 1000u);
  for (int threads : {2, 3, 8}) {
    const SelfIntersections parallel = run_with_threads(threads, [&] { return find_self_intersections(s); });
    EXPECT_EQ(parallel.count(), serial.count()) << threads;
    EXPECT_EQ(parallel.pairs, serial.pairs) << threads;
    EXPECT_EQ(run_with_threads(threads, [&] { return find_self_intersections(s, options); }).pairs, capped.pairs)
        << threads;
  }
}

TEST(SelfIntersections, InvalidInputThrows) {
  TriangleSoup s = test::grid(2, 2);
  s.triangles.push_back({0, 1, 99});
  EXPECT_THROW((void)find_self_intersections(s), InputError);
  s = test::grid(2, 2);
  s.positions[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)find_self_intersections(s), InputError);
  EXPECT_THROW(SelfIntersectionIndex{s}, InputError);
  s = test::grid(2, 2);
  s.positions.emplace_back(std::numeric_limits<double>::infinity(), 0, 0);  // not referenced: fine
  EXPECT_EQ(find_self_intersections(s).count(), 0u);
  const SelfIntersectionIndex index(s);
  const std::array<VertexId, 3> ids = {VertexId(), VertexId(), VertexId()};
  const std::array<Vec3, 3> bad = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, std::nan(""), 0)};
  EXPECT_THROW((void)index.intersects(bad, ids), InputError);
  EXPECT_THROW((void)index.intersecting_faces(bad, ids), InputError);
}

// ---- the index --------------------------------------------------------------------------------------------------

TEST(SelfIntersectionIndex, FacesOfTheSurfaceIntersectOnlyThemselves) {
  const TriangleSoup s = test::icosphere(3);
  const SelfIntersectionIndex index(s);
  EXPECT_EQ(index.num_faces(), s.triangles.size());
  for (std::uint32_t f = 0; f < s.triangles.size(); f += 7) {
    const Triangle& t = s.triangles[f];
    const std::array<VertexId, 3> ids = {VertexId(t[0]), VertexId(t[1]), VertexId(t[2])};
    const std::vector<FaceId> expected = {FaceId(f)};
    EXPECT_EQ(index.intersecting_faces(corners(s, f), ids), expected);
    const FaceId ignored[] = {FaceId(f)};
    EXPECT_FALSE(index.intersects(corners(s, f), ids, ignored));
  }
}

TEST(SelfIntersectionIndex, NewTrianglesAgreeWithThePairRule) {
  const TriangleSoup s = test::icosphere(3);
  const SelfIntersectionIndex index(s);
  Rng rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2), d(-0.3, 0.3);
  std::uniform_int_distribution<std::uint32_t> vertex(0, std::uint32_t(s.positions.size() - 1));
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // A new triangle on an existing vertex (by id) with two new corners, or three new corners.
    std::array<Vec3, 3> c;
    std::array<VertexId, 3> ids = {VertexId(), VertexId(), VertexId()};
    Triangle pair_ids = {kInvalidIndex, kInvalidIndex - 1, kInvalidIndex - 2};
    const Vec3 center(u(rng), u(rng), u(rng));
    for (auto& p : c) p = center + Vec3(d(rng), d(rng), d(rng));
    if (trial % 2 == 0) {
      const std::uint32_t v = vertex(rng);
      c[0] = s.positions[v];
      ids[0] = VertexId(v);
      pair_ids[0] = v;
    }
    std::vector<FaceId> expected;
    for (std::uint32_t f = 0; f < s.triangles.size(); ++f)
      if (faces_intersect(c, pair_ids, corners(s, f), s.triangles[f])) expected.push_back(FaceId(f));
    hits += !expected.empty();
    EXPECT_EQ(index.intersecting_faces(c, ids), expected) << trial;
    EXPECT_EQ(index.intersects(c, ids), !expected.empty()) << trial;
    if (!expected.empty()) {
      EXPECT_FALSE(index.intersects(c, ids, expected)) << trial;
    }
  }
  EXPECT_GT(hits, 30);
}

TEST(SelfIntersectionIndex, AMovedVertexIsANewPoint) {
  const Mesh mesh = test::make_mesh(test::icosphere(3));
  const SelfIntersectionIndex index(mesh);
  const VertexId v(0);
  std::vector<FaceId> star;
  mesh.for_each_face(v, [&](FaceId f) { star.push_back(f); });
  // Moving v: its new star, with the old star ignored, is tested against the rest of the surface.
  const auto new_star_intersects = [&](const Vec3& moved) {
    bool any = false;
    for (FaceId f : star) {
      std::array<Vec3, 3> c;
      std::array<VertexId, 3> ids;
      for (int k = 0; k < 3; ++k) {
        ids[k] = mesh.face_vertex(f, k);
        c[k] = ids[k] == v ? moved : mesh.position(ids[k]);
      }
      any |= index.intersects(c, ids, star);
    }
    return any;
  };
  const Vec3 p = mesh.position(v);
  EXPECT_FALSE(new_star_intersects(p)) << "unchanged";
  EXPECT_FALSE(new_star_intersects(p * 1.05)) << "a small move outwards";
  EXPECT_FALSE(new_star_intersects(-0.9 * p)) << "pulled inside, short of the far side";
  EXPECT_TRUE(new_star_intersects(-1.3 * p)) << "pulled through the far side";

  // One face of the star grown in its plane, away from its edge opposite v, so that it covers v's old
  // position: the other faces of the star touch it there, and v's id no longer makes that a shared vertex.
  const FaceId f = star.front();
  std::array<Vec3, 3> c;
  std::array<VertexId, 3> ids;
  int at = 0;
  for (int k = 0; k < 3; ++k) {
    ids[k] = mesh.face_vertex(f, k);
    c[k] = mesh.position(ids[k]);
    if (ids[k] == v) at = k;
  }
  const FaceId only_f[] = {f};
  EXPECT_FALSE(index.intersects(c, ids, only_f));
  c[at] += 0.1 * (c[at] - 0.5 * (c[(at + 1) % 3] + c[(at + 2) % 3]));
  EXPECT_TRUE(index.intersects(c, ids, only_f));
}

TEST(SelfIntersectionIndex, ADegenerateQueryIntersects) {
  const SelfIntersectionIndex index(test::icosphere(2));
  const std::array<Vec3, 3> c = {Vec3(5, 5, 5), Vec3(6, 6, 6), Vec3(7, 7, 7)};
  const std::array<VertexId, 3> ids = {VertexId(), VertexId(), VertexId()};
  EXPECT_TRUE(index.intersects(c, ids));
  EXPECT_TRUE(index.intersecting_faces(c, ids).empty());
  EXPECT_GT(index.memory_bytes(), 0u);
}

}  // namespace
}  // namespace evenmesh
