#include "engine/geometry/bvh.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/brute_force.h"
#include "engine/mesh/mesh.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace evenmesh {
namespace {

// Brute force is O(n) per query: keep the unoptimised (sanitizer) builds fast enough.
#ifdef NDEBUG
constexpr int kQueries = 500;
constexpr std::uint32_t kVertexStride = 7;  // every 7th icosphere vertex in the radial tie test
constexpr int kTiltedGrid = 20;
#else
constexpr int kQueries = 100;
constexpr std::uint32_t kVertexStride = 97;
constexpr int kTiltedGrid = 10;
#endif

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Vec3 random_direction(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  while (true) {
    const Vec3 d(n(rng), n(rng), n(rng));
    const double len = d.norm();
    if (len > 1e-6) return d / len;
  }
}

/// Random directions at radius U[0.9, 1.1]: near the unit sphere.
std::vector<Vec3> shell_queries(int n, Rng& rng) {
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) q.push_back(random_direction(rng) * uniform(rng, 0.9, 1.1));
  return q;
}

/// Uniform in [-h, h]^3.
std::vector<Vec3> box_queries(int n, double h, Rng& rng) {
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) q.emplace_back(uniform(rng, -h, h), uniform(rng, -h, h), uniform(rng, -h, h));
  return q;
}

/// Points on random faces of the soup, moved by up to `offset` in a random direction.
std::vector<Vec3> surface_queries(const TriangleSoup& s, int n, double offset, Rng& rng) {
  std::vector<Vec3> q;
  std::uniform_int_distribution<std::size_t> face(0, s.triangles.size() - 1);
  for (int i = 0; i < n; ++i) {
    const Triangle& t = s.triangles[face(rng)];
    double u = uniform(rng, 0, 1), v = uniform(rng, 0, 1);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Vec3 p = (1 - u - v) * s.positions[t[0]] + u * s.positions[t[1]] + v * s.positions[t[2]];
    q.push_back(p + random_direction(rng) * uniform(rng, 0, offset));
  }
  return q;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_bits(const ClosestHit& a, const ClosestHit& b) {
  return a.face == b.face && same_bits(a.distance, b.distance) && same_bits(a.point, b.point) &&
         same_bits(a.barycentric, b.barycentric);
}
bool same_bits(const SegmentHit& a, const SegmentHit& b) {
  return a.segment == b.segment && same_bits(a.distance, b.distance) && same_bits(a.point, b.point) &&
         same_bits(a.t, b.t);
}

std::string describe(const ClosestHit& h) {
  std::ostringstream os;
  os.precision(17);
  os << "face " << h.face.idx() << " d " << h.distance << " p (" << h.point.transpose() << ")";
  return os.str();
}
std::string describe(const SegmentHit& h) {
  std::ostringstream os;
  os.precision(17);
  os << "segment " << h.segment << " d " << h.distance << " t " << h.t << " p (" << h.point.transpose() << ")";
  return os.str();
}

/// Embree against brute force: the same face (tie rule) and, because both use the same kernel, the same
/// point and distance bit for bit (checked as well at 1e-9 relative, the contract the remesher relies on).
void expect_matches_brute_force(const TriangleSoup& s, const std::vector<Vec3>& queries) {
  const TriangleBvh bvh(s.positions, s.triangles);
  int face_mismatches = 0, distance_mismatches = 0, bit_mismatches = 0;
  std::string first;
  for (const Vec3& q : queries) {
    const ClosestHit a = bvh.closest_point(q);
    const ClosestHit b = brute_force_closest_point(s.positions, s.triangles, q);
    const bool face_ok = a.face == b.face;
    const bool dist_ok = std::abs(a.distance - b.distance) <= 1e-9 * std::max(1.0, b.distance);
    const bool bits_ok = same_bits(a, b);
    face_mismatches += !face_ok;
    distance_mismatches += !dist_ok;
    bit_mismatches += !bits_ok;
    if (!bits_ok && first.empty()) first = "bvh " + describe(a) + " vs brute " + describe(b);
  }
  EXPECT_EQ(face_mismatches, 0) << first;
  EXPECT_EQ(distance_mismatches, 0) << first;
  EXPECT_EQ(bit_mismatches, 0) << first;
}

const TriangleSoup& sphere() {
  static const TriangleSoup s = test::icosphere(5);  // 20,480 triangles
  return s;
}
const TriangleSoup& donut() {
  static const TriangleSoup s = test::torus(128, 80);  // 20,480 triangles
  return s;
}

// ---- TriangleBvh against brute force ----------------------------------------------------------------------

TEST(BvhTriangle, IcosphereShellMatchesBruteForce) {
  ASSERT_EQ(sphere().triangles.size(), 20480u);
  Rng rng(1);
  expect_matches_brute_force(sphere(), shell_queries(kQueries, rng));
}

TEST(BvhTriangle, IcosphereBoxMatchesBruteForce) {
  Rng rng(2);
  expect_matches_brute_force(sphere(), box_queries(kQueries, 1.5, rng));
}

TEST(BvhTriangle, TorusShellMatchesBruteForce) {
  Rng rng(3);
  expect_matches_brute_force(donut(), surface_queries(donut(), kQueries, 0.1, rng));
}

TEST(BvhTriangle, TorusBoxMatchesBruteForce) {
  Rng rng(4);
  expect_matches_brute_force(donut(), box_queries(kQueries, 3.0, rng));
}

TEST(BvhTriangle, ShuffledTriangleOrderMatchesBruteForce) {
  // The BVH groups triangles in clusters by the Morton order of their centroids, not by index: a soup in
  // random order (as some exporters write them) must give the same answers, ties included.
  TriangleSoup s = sphere();
  Rng rng(11);
  std::shuffle(s.triangles.begin(), s.triangles.end(), rng);
  expect_matches_brute_force(s, shell_queries(kQueries, rng));
  expect_matches_brute_force(s, box_queries(kQueries / 4, 1.5, rng));
}

TEST(BvhTriangle, ExactTiesGoToSmallestFace) {
  // Above a grid vertex every incident triangle's closest point is the vertex itself, so all of them are at
  // exactly the same distance: the smallest incident face must win, whatever the traversal order.
  TriangleSoup g = test::grid(12, 9, 0.25, true);
  Rng rng(13);
  std::shuffle(g.triangles.begin(), g.triangles.end(), rng);  // face ids unrelated to the layout
  const TriangleBvh bvh(g.positions, g.triangles);
  for (std::uint32_t v = 0; v < g.positions.size(); ++v) {
    std::uint32_t expected = kInvalidIndex;
    for (std::uint32_t f = 0; f < g.triangles.size(); ++f)
      if (std::find(g.triangles[f].begin(), g.triangles[f].end(), v) != g.triangles[f].end())
        expected = std::min(expected, f);
    for (const double z : {0.5, -0.125, 0.0}) {
      const Vec3 q = g.positions[v] + Vec3(0, 0, z);
      const ClosestHit h = bvh.closest_point(q);
      EXPECT_EQ(h.face.idx(), expected) << "vertex " << v << " z " << z;
      EXPECT_EQ(h.distance, std::abs(z));
      EXPECT_TRUE(same_bits(h, brute_force_closest_point(g.positions, g.triangles, q)));
      EXPECT_TRUE(same_bits(h, bvh.closest_point(q, FaceId(std::uint32_t(g.triangles.size() - 1 - v)))));
    }
  }
  // Radially outside an icosphere vertex the closest point is that vertex for all its triangles.
  const TriangleSoup& s = sphere();
  const TriangleBvh sb(s.positions, s.triangles);
  for (std::uint32_t v = 0; v < s.positions.size(); v += kVertexStride) {
    const Vec3 q = 1.05 * s.positions[v];
    const ClosestHit h = sb.closest_point(q);
    const ClosestHit b = brute_force_closest_point(s.positions, s.triangles, q);
    EXPECT_TRUE(same_bits(h, b)) << describe(h) << " vs " << describe(b);
    EXPECT_EQ(h.point, s.positions[v]);
  }
}

TEST(BvhTriangle, NearTiesOnTiltedGridMatchBruteForce) {
  // A tilted, shifted grid (coordinates not representable in float) queried at and just off its vertices:
  // all incident triangles are within rounding of the same distance, and the float BVH must not cull the
  // one the double-precision tie rule picks (this needs the inflated search radius).
  TriangleSoup g = test::grid(kTiltedGrid, kTiltedGrid, 0.1);
  Rng rng(14);
  std::shuffle(g.triangles.begin(), g.triangles.end(), rng);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX())).toRotationMatrix();
  const Vec3 shift(1.0 / 3.0, -std::sqrt(2.0), 0.1 * std::numbers::pi);
  for (Vec3& p : g.positions) p = rotation * p + shift;
  const Vec3 normal = rotation * Vec3::UnitZ();
  std::vector<Vec3> queries;
  for (const Vec3& p : g.positions)
    for (const double z : {0.0, 1e-12, -1e-9, 3e-8, 1e-6, 0.05}) queries.push_back(p + z * normal);
  for (int i = 0; i + 1 < int(g.positions.size()); i += 3)  // edge midpoints
    queries.push_back(0.5 * (g.positions[std::size_t(i)] + g.positions[std::size_t(i + 1)]) + 1e-9 * normal);
  expect_matches_brute_force(g, queries);
}

TEST(BvhTriangle, DegenerateTrianglesBehaveLikeEdges) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {3, 3, 3}};
  s.triangles = {{0, 1, 2}, {4, 4, 4}, {0, 2, 3}};  // collinear, a point, a proper triangle
  const TriangleBvh bvh(s.positions, s.triangles);
  Rng rng(5);
  for (const Vec3& q : box_queries(500, 4.0, rng)) {
    const ClosestHit h = bvh.closest_point(q);
    EXPECT_TRUE(std::isfinite(h.distance));
    EXPECT_TRUE(same_bits(h, brute_force_closest_point(s.positions, s.triangles, q))) << describe(h);
  }
  const ClosestHit h = bvh.closest_point(Vec3(3, 3, 4));
  EXPECT_EQ(h.face, FaceId(1));
  EXPECT_EQ(h.distance, 1.0);
}

// ---- hints -----------------------------------------------------------------------------------------------

TEST(BvhTriangle, HintedEqualsUnhintedBitwise) {
  const TriangleSoup& s = sphere();
  const TriangleBvh bvh(s.positions, s.triangles);
  Rng rng(6);
  std::uniform_int_distribution<std::uint32_t> face(0, std::uint32_t(s.triangles.size() - 1));
  std::vector<Vec3> queries = shell_queries(kQueries, rng);
  const std::vector<Vec3> box = box_queries(kQueries, 1.5, rng);
  queries.insert(queries.end(), box.begin(), box.end());
  int mismatches = 0;
  for (const Vec3& q : queries) {
    const ClosestHit plain = bvh.closest_point(q);
    for (const FaceId hint : {FaceId(face(rng)), plain.face, FaceId(), FaceId(std::uint32_t(s.triangles.size())),
                              FaceId(kInvalidIndex - 1)}) {
      const ClosestHit hinted = bvh.closest_point(q, hint);
      if (!same_bits(plain, hinted)) {
        ++mismatches;
        ADD_FAILURE() << "hint " << hint.idx() << ": " << describe(hinted) << " vs " << describe(plain);
      }
    }
    if (mismatches > 10) break;
  }
  EXPECT_EQ(mismatches, 0);
}

// ---- batches ---------------------------------------------------------------------------------------------

TEST(BvhTriangle, BatchEqualsSingleAndIgnoresThreadCount) {
  const TriangleSoup& s = sphere();
  const TriangleBvh bvh(s.positions, s.triangles);
  Rng rng(7);
  std::vector<Vec3> queries = shell_queries(3 * kQueries + 2500, rng);  // above the Morton threshold
  const std::vector<Vec3> box = box_queries(kQueries, 1.5, rng);
  queries.insert(queries.end(), box.begin(), box.end());
  std::uniform_int_distribution<std::uint32_t> face(0, std::uint32_t(s.triangles.size() - 1));
  std::vector<FaceId> hints;
  for (std::size_t i = 0; i < queries.size(); ++i) hints.push_back(i % 5 == 0 ? FaceId() : FaceId(face(rng)));

  std::vector<ClosestHit> one(queries.size()), two(queries.size()), hinted(queries.size());
  run_with_threads(1, [&] { bvh.closest_points(queries, one); });
  run_with_threads(2, [&] { bvh.closest_points(queries, two); });
  run_with_threads(2, [&] { bvh.closest_points(queries, hinted, hints); });
  std::vector<ClosestHit> hinted1(queries.size());
  run_with_threads(1, [&] { bvh.closest_points(queries, hinted1, hints); });
  int mismatches = 0;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const ClosestHit single = bvh.closest_point(queries[i]);
    mismatches += !same_bits(single, one[i]);
    mismatches += !same_bits(single, two[i]);
    mismatches += !same_bits(single, hinted[i]);
    mismatches += !same_bits(single, hinted1[i]);
  }
  EXPECT_EQ(mismatches, 0);

  // Small batches (no Morton sort) and the size checks.
  std::vector<ClosestHit> few(10);
  bvh.closest_points(std::span(queries).first(10), few);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(same_bits(few[i], one[i]));
  EXPECT_THROW(bvh.closest_points(queries, std::span(few)), InputError);
  EXPECT_THROW(bvh.closest_points(std::span(queries).first(10), few, std::span(hints).first(3)), InputError);
  bvh.closest_points({}, {});
}

// ---- rays ------------------------------------------------------------------------------------------------

TEST(BvhTriangle, RaysHitSphereAtAnalyticDistance) {
  const TriangleSoup& s = sphere();
  const TriangleBvh bvh(s.positions, s.triangles);
  Rng rng(8);
  for (int i = 0; i < 500; ++i) {
    const Vec3 d = random_direction(rng);
    // From the centre: the hit lies on the polyhedron, within its sag (< 1e-3) of the unit sphere.
    const auto h = bvh.intersect(Vec3::Zero(), 2.0 * d, 0.0, std::numeric_limits<double>::infinity());
    ASSERT_TRUE(h.has_value());
    EXPECT_NEAR(2.0 * h->t, 1.0, 1e-3);
    // Exactly on the plane of the reported face, with consistent barycentric coordinates.
    const Triangle& t = s.triangles[h->face.idx()];
    const Vec3& a = s.positions[t[0]];
    const Vec3& b = s.positions[t[1]];
    const Vec3& c = s.positions[t[2]];
    const Vec3 p = 2.0 * h->t * d;
    const Vec3 n = (b - a).cross(c - a).normalized();
    EXPECT_NEAR(n.dot(p - a), 0.0, 1e-12);
    EXPECT_NEAR((h->barycentric[0] * a + h->barycentric[1] * b + h->barycentric[2] * c - p).norm(), 0.0, 1e-9);
    EXPECT_GE(h->barycentric.minCoeff(), 0.0);
    EXPECT_NEAR(h->barycentric.sum(), 1.0, 1e-12);
    // From outside, towards the centre: the first hit is the near side, at 3 - r.
    const Vec3 o = 4.0 * d;
    const auto outer = bvh.intersect(o, -d, 0.0, 10.0);
    ASSERT_TRUE(outer.has_value());
    EXPECT_NEAR(outer->t, 3.0, 1e-3);
    // A ray that stops short misses.
    EXPECT_FALSE(bvh.intersect(o, -d, 0.0, 2.9).has_value());
    // A tangent-free miss: offset sideways by 2.
    const Vec3 side = d.unitOrthogonal();
    EXPECT_FALSE(bvh.intersect(o + 2.0 * side, -d, 0.0, 100.0).has_value());
  }
  EXPECT_THROW((void)bvh.intersect(Vec3::Zero(), Vec3::Zero(), 0, 1), InputError);
  EXPECT_THROW((void)bvh.intersect(Vec3::Zero(), Vec3::UnitX(), 2, 1), InputError);
  EXPECT_THROW((void)bvh.intersect(Vec3::Zero(), Vec3::UnitX(), -1, 1), InputError);
}

std::string describe(const std::optional<RayHit>& h) {
  if (!h) return "miss";
  std::ostringstream os;
  os.precision(17);
  os << "face " << h->face.idx() << " t " << h->t << " bary " << h->barycentric.transpose();
  return os.str();
}

bool same_bits(const std::optional<RayHit>& a, const std::optional<RayHit>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->face == b->face && std::bit_cast<std::uint64_t>(a->t) == std::bit_cast<std::uint64_t>(b->t) &&
         std::bit_cast<std::uint64_t>(a->barycentric[0]) == std::bit_cast<std::uint64_t>(b->barycentric[0]) &&
         std::bit_cast<std::uint64_t>(a->barycentric[1]) == std::bit_cast<std::uint64_t>(b->barycentric[1]) &&
         std::bit_cast<std::uint64_t>(a->barycentric[2]) == std::bit_cast<std::uint64_t>(b->barycentric[2]);
}

TEST(BvhTriangle, RaysMatchBruteForce) {
  // Every ray the BVH reports is the brute-force minimum of (t, triangle index), bit for bit: random rays
  // from inside and outside, bounded and unbounded, with t_near > 0, and rays aimed exactly at vertices and
  // edge midpoints (hits shared by several triangles, where the tie rule decides), also from far away, on a
  // shuffled soup.
  TriangleSoup s = donut();
  Rng rng(12);
  std::shuffle(s.triangles.begin(), s.triangles.end(), rng);
  const TriangleBvh bvh(s.positions, s.triangles);
  int mismatches = 0, hits = 0;
  std::string first;
  const auto check = [&](const Vec3& o, const Vec3& d, double t_near, double t_far) {
    const auto a = bvh.intersect(o, d, t_near, t_far);
    const auto b = brute_force_intersect(s.positions, s.triangles, o, d, t_near, t_far);
    hits += b.has_value();
    if (same_bits(a, b)) return;
    if (first.empty()) first = "bvh " + describe(a) + " vs brute " + describe(b);
    ++mismatches;
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kQueries; ++i) {
    const Vec3 o(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -1, 1));
    const Vec3 d = random_direction(rng) * uniform(rng, 0.5, 2.0);
    check(o, d, 0.0, inf);
    check(o, d, uniform(rng, 0.0, 1.0), uniform(rng, 1.0, 4.0));
    // At a vertex and at an edge midpoint of a random triangle, from a random point.
    const Triangle& t = s.triangles[std::uniform_int_distribution<std::size_t>(0, s.triangles.size() - 1)(rng)];
    const Vec3 vertex = s.positions[t[0]], midpoint = 0.5 * (s.positions[t[1]] + s.positions[t[2]]);
    check(o, vertex - o, 0.0, inf);
    check(o, midpoint - o, 0.0, 2.0);
    // From far away (the float ray then starts where it enters the data's box).
    const Vec3 far = 500.0 * random_direction(rng);
    check(far, vertex - far, 0.0, inf);
    check(far, (midpoint - far) / 1000.0, 0.0, 2000.0);
  }
  EXPECT_GT(hits, kQueries);
  EXPECT_EQ(mismatches, 0) << "first: " << first;
}

// ---- from_mesh -------------------------------------------------------------------------------------------

TEST(BvhTriangle, FromMeshSkipsDeletedFacesAndReportsMeshFaceIds) {
  Mesh mesh = test::make_mesh(test::icosphere(3));
  const std::vector<FaceId> dead = {FaceId(0), FaceId(17), FaceId(500), FaceId(mesh.face_capacity() - 1)};
  for (const FaceId f : dead) mesh.delete_face(f);  // the mesh is no longer valid; the BVH does not care
  const TriangleBvh bvh = TriangleBvh::from_mesh(mesh);
  EXPECT_EQ(bvh.num_triangles(), mesh.num_faces());

  // Oracle: brute force over the live faces, mapped back to mesh face ids.
  std::vector<Triangle> live;
  std::vector<std::uint32_t> face_of;
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    live.push_back({mesh.face_vertex(FaceId(f), 0).idx(), mesh.face_vertex(FaceId(f), 1).idx(),
                    mesh.face_vertex(FaceId(f), 2).idx()});
    face_of.push_back(f);
  }
  Rng rng(9);
  std::vector<Vec3> queries = shell_queries(kQueries, rng);
  for (const FaceId f : dead) {  // right above the holes
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.position(mesh.face_vertex(f, k)) / 3.0;
    queries.push_back(1.01 * c);
  }
  for (const Vec3& q : queries) {
    const ClosestHit h = bvh.closest_point(q);
    ClosestHit b = brute_force_closest_point(mesh.positions(), live, q);
    b.face = FaceId(face_of[b.face.idx()]);
    EXPECT_TRUE(same_bits(h, b)) << describe(h) << " vs " << describe(b);
    EXPECT_FALSE(mesh.is_deleted(h.face));
    // A deleted face as a hint is ignored.
    EXPECT_TRUE(same_bits(h, bvh.closest_point(q, dead[1])));
    EXPECT_TRUE(same_bits(h, bvh.closest_point(q, h.face)));
  }
  const auto ray = bvh.intersect(Vec3::Zero(), Vec3::UnitZ(), 0, 10);
  ASSERT_TRUE(ray.has_value());
  EXPECT_FALSE(mesh.is_deleted(ray->face));

  // Without deleted faces the ids are the mesh's too (identity).
  const Mesh whole = test::make_mesh(test::icosphere(2));
  const TriangleBvh wb = TriangleBvh::from_mesh(whole);
  EXPECT_EQ(wb.num_triangles(), whole.num_faces());
  const ClosestHit h = wb.closest_point(Vec3(0.1, 0.2, 1.5));
  std::vector<Triangle> all;
  for (std::uint32_t f = 0; f < whole.face_capacity(); ++f)
    all.push_back({whole.face_vertex(FaceId(f), 0).idx(), whole.face_vertex(FaceId(f), 1).idx(),
                   whole.face_vertex(FaceId(f), 2).idx()});
  EXPECT_TRUE(same_bits(h, brute_force_closest_point(whole.positions(), all, Vec3(0.1, 0.2, 1.5))));
}

// ---- misc: empty, errors, memory, moves ------------------------------------------------------------------

// The facing filter is the brute-force minimum over the triangles that pass it (normal within the cone and
// within max_distance), with the same face ids: a thin double sheet, queried between the sheets, must give
// the sheet whose normal the direction points along.
TEST(BvhTriangle, FacingQueryMatchesFilteredBruteForce) {
  TriangleSoup s = test::torus(64, 40);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), dir(-1.0, 1.0);
  const TriangleBvh bvh(s.positions, s.triangles);
  int checked = 0, found = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec3 q(u(rng), u(rng), 0.4 * u(rng));
    Vec3 d(dir(rng), dir(rng), dir(rng));
    if (d.squaredNorm() == 0) continue;
    d.normalize();
    const double min_cos = k % 2 ? 0.0 : 0.5, max_distance = k % 3 ? 1e300 : 0.6;
    std::vector<Triangle> kept;
    std::vector<std::uint32_t> ids;
    for (std::uint32_t f = 0; f < s.triangles.size(); ++f) {
      const Triangle& t = s.triangles[f];
      const Vec3 n = (s.positions[t[1]] - s.positions[t[0]]).cross(s.positions[t[2]] - s.positions[t[0]]);
      if (n.norm() > 0 && n.dot(d) >= min_cos * n.norm()) {
        kept.push_back(t);
        ids.push_back(f);
      }
    }
    const ClosestHit a = bvh.closest_point_facing(
        q, d, min_cos, max_distance == 1e300 ? std::numeric_limits<double>::infinity() : max_distance);
    ClosestHit b = brute_force_closest_point(s.positions, kept, q);
    if (b.valid()) b.face = FaceId(ids[b.face.idx()]);
    if (!b.valid() || b.distance > max_distance) {
      EXPECT_FALSE(a.valid()) << describe(a);
      ++checked;
      continue;
    }
    ASSERT_TRUE(a.valid()) << "brute force found " << describe(b);
    EXPECT_TRUE(same_bits(a, b)) << describe(a) << " vs " << describe(b);
    ++checked;
    ++found;
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(checked - found, 10);  // the radius and the cone both leave some queries without a face
}

TEST(BvhTriangle, FacingQueryNeverTakesTheSheetBehind) {
  // Two parallel unit squares 0.01 apart facing away from each other (a thin plate's two sides).
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0.01}, {1, 0, 0.01}, {1, 1, 0.01}, {0, 1, 0.01}};
  s.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};  // bottom faces -z, top faces +z
  const TriangleBvh bvh(s.positions, s.triangles);
  const Vec3 q(0.5, 0.4, 0.002);  // nearer the bottom sheet
  EXPECT_LT(bvh.closest_point(q).face.idx(), 2u);
  const ClosestHit up = bvh.closest_point_facing(q, Vec3(0, 0, 1), 0.0, 1.0);
  ASSERT_TRUE(up.valid());
  EXPECT_GE(up.face.idx(), 2u);
  EXPECT_NEAR(up.distance, 0.008, 1e-12);
  EXPECT_FALSE(bvh.closest_point_facing(q, Vec3(0, 0, 1), 0.0, 0.005).valid());
  EXPECT_THROW((void)bvh.closest_point_facing(q, Vec3::Zero(), 0.0, 1.0), InputError);
}

TEST(BvhTriangle, EmptyTriangleSet) {
  const std::vector<Vec3> positions = {{0, 0, 0}};
  const TriangleBvh bvh(positions, std::span<const Triangle>());
  EXPECT_EQ(bvh.num_triangles(), 0u);
  const ClosestHit h = bvh.closest_point(Vec3(1, 2, 3));
  EXPECT_FALSE(h.valid());
  EXPECT_TRUE(std::isinf(h.distance));
  EXPECT_FALSE(bvh.intersect(Vec3::Zero(), Vec3::UnitX(), 0, 1).has_value());
  EXPECT_TRUE(same_bits(h, brute_force_closest_point(positions, {}, Vec3(1, 2, 3))));
}

TEST(BvhTriangle, InvalidInputThrows) {
  const std::vector<Vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Triangle> bad_index = {{0, 1, 3}};
  EXPECT_THROW((void)TriangleBvh(positions, bad_index), InputError);
  std::vector<Vec3> nan_positions = positions;
  nan_positions[2].x() = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Triangle> tri = {{0, 1, 2}};
  EXPECT_THROW((void)TriangleBvh(nan_positions, tri), InputError);
  // An unreferenced bad vertex is fine.
  nan_positions.push_back(nan_positions[2]);
  nan_positions[2] = positions[2];
  const TriangleBvh ok(nan_positions, tri);
  EXPECT_EQ(ok.closest_point(Vec3(0.2, 0.2, 1)).distance, 1.0);
  EXPECT_THROW((void)ok.closest_point(Vec3(std::numeric_limits<double>::infinity(), 0, 0)), InputError);
  EXPECT_THROW((void)ok.closest_point(Vec3(1e20, 0, 0)), InputError);
  const std::vector<Vec3> qs = {Vec3::Zero(), Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0)};
  std::vector<ClosestHit> out(2);
  EXPECT_THROW(ok.closest_points(qs, out), InputError);
}

TEST(BvhTriangle, ASharedSoupGivesTheSameAnswersWithoutACopy) {
  // The remesher builds its reference surfaces on a snapshot's soup: same queries, same bits, and the soup
  // is neither copied (memory_bytes) nor released while the BVH lives.
  auto soup = std::make_shared<TriangleSoup>(donut());
  const TriangleBvh copied(soup->positions, soup->triangles);
  const TriangleBvh shared{std::shared_ptr<const TriangleSoup>(soup)};
  EXPECT_EQ(shared.num_triangles(), copied.num_triangles());
  EXPECT_EQ(shared.positions().data(), soup->positions.data());
  EXPECT_EQ(shared.triangles().data(), soup->triangles.data());
  EXPECT_LE(shared.memory_bytes() + soup->positions.size() * sizeof(Vec3) + soup->triangles.size() * sizeof(Triangle),
            copied.memory_bytes());
  const std::weak_ptr<TriangleSoup> watch = soup;
  soup.reset();
  EXPECT_FALSE(watch.expired()) << "the BVH must keep the shared soup alive";
  Rng rng(77);
  const std::vector<Vec3> queries = box_queries(2000, 1.6, rng);
  int mismatches = 0;
  for (const Vec3& q : queries) {
    mismatches += !same_bits(copied.closest_point(q), shared.closest_point(q));
    const Vec3 d = random_direction(rng);
    const auto a = copied.intersect(q, d, 0, 10), b = shared.intersect(q, d, 0, 10);
    mismatches += a.has_value() != b.has_value() || (a && (a->face != b->face || a->t != b->t));
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(BvhTriangle, MemoryAndMoves) {
  const TriangleSoup& s = sphere();
  TriangleBvh bvh(s.positions, s.triangles);
  // Our copy of the soup and the cluster order (4 bytes per triangle); no float copy for Embree.
  EXPECT_GE(bvh.memory_bytes(), s.positions.size() * sizeof(Vec3) + s.triangles.size() * (sizeof(Triangle) + 4));
  const EmbreeMemory m = bvh.embree_memory();
  EXPECT_GT(m.current_bytes, 0);
  EXPECT_GE(m.peak_bytes, m.current_bytes);
  const Vec3 q(0.3, -0.2, 0.9);
  const ClosestHit before = bvh.closest_point(q);
  TriangleBvh moved(std::move(bvh));
  EXPECT_TRUE(same_bits(before, moved.closest_point(q)));
  TriangleBvh other(test::icosphere(1).positions, test::icosphere(1).triangles);
  other = std::move(moved);
  EXPECT_TRUE(same_bits(before, other.closest_point(q)));
}

// ---- SegmentBvh ------------------------------------------------------------------------------------------

void expect_segments_match_brute_force(const std::vector<Vec3>& positions, const std::vector<Segment>& segments,
                                       const std::vector<Vec3>& queries) {
  const SegmentBvh bvh(positions, segments);
  EXPECT_EQ(bvh.num_segments(), segments.size());
  int mismatches = 0;
  std::string first;
  std::vector<SegmentHit> batch1(queries.size()), batch2(queries.size());
  run_with_threads(1, [&] { bvh.closest_points(queries, batch1); });
  run_with_threads(2, [&] { bvh.closest_points(queries, batch2); });
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const SegmentHit a = bvh.closest_point(queries[i]);
    const SegmentHit b = brute_force_closest_point_on_segments(positions, segments, queries[i]);
    const bool ok = same_bits(a, b) && same_bits(a, batch1[i]) && same_bits(a, batch2[i]) &&
                    std::abs(a.distance - b.distance) <= 1e-9 * std::max(1.0, b.distance);
    mismatches += !ok;
    if (!ok && first.empty()) first = describe(a) + " vs brute " + describe(b);
  }
  EXPECT_EQ(mismatches, 0) << first;
}

TEST(BvhSegment, TubeBoundaryLoopsMatchBruteForce) {
  const int nu = 48, nv = 6;
  const TriangleSoup tube = test::tube(nu, nv, 1.0, 2.0);
  std::vector<Segment> loops;
  for (int ring : {0, nv})
    for (int i = 0; i < nu; ++i)
      loops.push_back({std::uint32_t(ring * nu + i), std::uint32_t(ring * nu + (i + 1) % nu)});
  Rng rng(10);
  std::vector<Vec3> queries = box_queries(kQueries, 1.5, rng);
  for (Vec3& q : queries) q.z() += 1.0;
  // Ties: on the axis every segment of a ring is (nearly) equidistant; at a ring vertex two segments are at
  // exactly distance zero (the smaller index must win).
  for (int k = 0; k <= 20; ++k) queries.emplace_back(0, 0, -0.5 + 0.15 * k);
  for (int i = 0; i < nu; ++i) queries.push_back(tube.positions[std::size_t(i)]);
  for (int i = 0; i < nu; ++i) queries.push_back(tube.positions[std::size_t(nv * nu + i)] * 1.3);
  expect_segments_match_brute_force(tube.positions, loops, queries);
}

TEST(BvhSegment, ExactTiesGoToSmallestSegment) {
  // Lattice segments with integer end points, in shuffled order: above a lattice point every incident
  // segment's closest point is that point, exactly, so the smallest incident index must win.
  const int n = 12;
  std::vector<Vec3> positions;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) positions.emplace_back(i, j, 0);
  auto id = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  std::vector<Segment> segments;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      if (i < n) segments.push_back({id(i, j), id(i + 1, j)});
      if (j < n) segments.push_back({id(i, j + 1), id(i, j)});
    }
  Rng rng(12);
  std::shuffle(segments.begin(), segments.end(), rng);
  const SegmentBvh bvh(positions, segments);
  std::vector<Vec3> queries;
  for (std::uint32_t v = 0; v < positions.size(); ++v) {
    std::uint32_t expected = kInvalidIndex;
    for (std::uint32_t s = 0; s < segments.size(); ++s)
      if (segments[s][0] == v || segments[s][1] == v) expected = std::min(expected, s);
    for (const double z : {0.0, 0.75, -3.0}) {
      const Vec3 q = positions[v] + Vec3(0, 0, z);
      queries.push_back(q);
      const SegmentHit h = bvh.closest_point(q);
      EXPECT_EQ(h.segment, expected) << "vertex " << v;
      EXPECT_EQ(h.distance, std::abs(z));
      EXPECT_EQ(h.point, positions[v]);
    }
  }
  expect_segments_match_brute_force(positions, segments, queries);
}

TEST(BvhSegment, RandomSoupsMatchBruteForce) {
  Rng rng(11);
  for (const int count : {1, 7, 300, 3000}) {
    std::vector<Vec3> positions;
    std::vector<Segment> segments;
    for (int i = 0; i < count; ++i) {
      const Vec3 a(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      const Vec3 d = random_direction(rng) * uniform(rng, 0, 0.3);
      positions.push_back(a);
      positions.push_back(i % 50 == 0 ? a : Vec3(a + d));  // a few zero-length segments
      segments.push_back({std::uint32_t(2 * i), std::uint32_t(2 * i + 1)});
    }
    for (int i = 0; i + 1 < count; i += 9) segments.push_back({std::uint32_t(2 * i + 1), std::uint32_t(2 * i + 2)});
    std::vector<Vec3> queries = box_queries(count >= 300 ? kQueries : 200, 1.5, rng);
    queries.insert(queries.end(), positions.begin(), positions.begin() + std::min<std::ptrdiff_t>(50, count));
    expect_segments_match_brute_force(positions, segments, queries);
  }
}

TEST(BvhSegment, EmptySegmentSet) {
  const std::vector<Vec3> positions = {{0, 0, 0}, {1, 0, 0}};
  const SegmentBvh bvh(positions, std::span<const Segment>());
  EXPECT_EQ(bvh.num_segments(), 0u);
  const SegmentHit h = bvh.closest_point(Vec3(1, 1, 1));
  EXPECT_FALSE(h.valid());
  EXPECT_EQ(h.segment, kInvalidIndex);
  EXPECT_TRUE(std::isinf(h.distance));
  EXPECT_TRUE(same_bits(h, brute_force_closest_point_on_segments(positions, {}, Vec3(1, 1, 1))));
  std::vector<Vec3> queries(3000, Vec3(0.5, 0.5, 0.5));
  std::vector<SegmentHit> out(queries.size());
  bvh.closest_points(queries, out);
  for (const SegmentHit& o : out) EXPECT_FALSE(o.valid());
  const SegmentBvh none{std::span<const Vec3>(), std::span<const Segment>()};
  EXPECT_FALSE(none.closest_point(Vec3::Zero()).valid());
}

TEST(BvhSegment, InvalidInputThrows) {
  const std::vector<Vec3> positions = {{0, 0, 0}, {1, 0, 0}};
  const std::vector<Segment> bad = {{0, 2}};
  EXPECT_THROW((void)SegmentBvh(positions, bad), InputError);
  const std::vector<Vec3> inf_positions = {{0, 0, 0}, {std::numeric_limits<double>::infinity(), 0, 0}};
  const std::vector<Segment> seg = {{0, 1}};
  EXPECT_THROW((void)SegmentBvh(inf_positions, seg), InputError);
  const SegmentBvh ok(positions, seg);
  EXPECT_THROW((void)ok.closest_point(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)), InputError);
  EXPECT_GT(ok.memory_bytes(), 0u);
  EXPECT_GT(ok.embree_memory().peak_bytes, 0);
  const SegmentHit h = ok.closest_point(Vec3(0.25, 1, 0));
  EXPECT_EQ(h.segment, 0u);
  EXPECT_EQ(h.t, 0.25);
  EXPECT_EQ(h.distance, 1.0);
}

}  // namespace
}  // namespace evenmesh
