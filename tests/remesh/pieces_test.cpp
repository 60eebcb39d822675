// Remeshing a piece of a larger surface (what evenmesh-mpi does with each slab and band): a fixed boundary
// stays bit for bit where it was, and a reference of its own keeps the piece on the original surface.
#include "engine/core/error.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "engine/geometry/bvh.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>

namespace evenmesh {
namespace {

using test::icosphere;

using Key = std::tuple<double, double, double>;
Key key(const Vec3& p) { return {p[0], p[1], p[2]}; }

/// The faces of `soup` whose centroid has z below (or above) `cut`, compacted.
TriangleSoup half(const TriangleSoup& soup, double cut, bool below) {
  TriangleSoup out;
  std::vector<std::uint32_t> map(soup.positions.size(), kInvalidIndex);
  for (const Triangle& t : soup.triangles) {
    const double z = (soup.positions[t[0]][2] + soup.positions[t[1]][2] + soup.positions[t[2]][2]) / 3;
    if ((z < cut) != below) continue;
    Triangle n;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& m = map[t[std::size_t(k)]];
      if (m == kInvalidIndex) m = std::uint32_t(out.positions.size()), out.positions.push_back(soup.positions[t[std::size_t(k)]]);
      n[std::size_t(k)] = m;
    }
    out.triangles.push_back(n);
  }
  return out;
}

std::set<Key> boundary_positions(const Mesh& mesh) {
  std::set<Key> out;
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v)
    if (!mesh.is_deleted(VertexId(v)) && mesh.is_boundary(VertexId(v))) out.insert(key(mesh.position(VertexId(v))));
  return out;
}

RemeshOptions piece_options() {
  RemeshOptions o;
  o.emin = 0.08;
  o.emax = 0.12;
  o.iterations = 15;
  o.boundary = BoundaryMode::kFixed;
  return o;
}

TEST(Pieces, AFixedBoundaryKeepsEveryVertexBitForBit) {
  // Half a sphere: its cut is a zigzag of the icosphere's edges (about 0.08 long), which the remesh may not
  // touch, however far the interval's edges are from them.
  const TriangleSoup lower = half(icosphere(4), 0.1, true);
  const Mesh input = build_mesh(lower).mesh;
  const std::set<Key> before = boundary_positions(input);
  ASSERT_GT(before.size(), 20u);
  const RemeshResult r = remesh(input, piece_options());
  EXPECT_EQ(boundary_positions(r.mesh), before);
  EXPECT_GT(r.mesh.num_faces(), 0u);
}

TEST(Pieces, TwoHalvesRemeshedApartMeetAgain) {
  // Both halves of the sphere, remeshed on their own with the cut fixed: welded by position, they close.
  const TriangleSoup sphere = icosphere(4);
  std::set<Key> rims[2];
  std::size_t faces = 0;
  for (int side = 0; side < 2; ++side) {
    const RemeshResult r = remesh(build_mesh(half(sphere, 0.1, side == 0)).mesh, piece_options());
    rims[side] = boundary_positions(r.mesh);
    faces += r.mesh.num_faces();
  }
  EXPECT_EQ(rims[0], rims[1]);
  EXPECT_GT(faces, 1000u);
}

TEST(Pieces, AReferenceOfItsOwnKeepsThePieceOnIt) {
  // The piece: half of a remesh of a coarse polyhedron inscribed in the unit sphere (so that its cut's
  // edges are inside the interval, as a band's rim is); the reference: a fine sphere. With the reference,
  // the output's vertices lie on the fine sphere; without it, on the coarse polyhedron, up to 0.02 inside.
  RemeshOptions whole = piece_options();
  whole.boundary = BoundaryMode::kResample;
  whole.fit.enabled = false;
  const TriangleSoup coarse = to_soup(remesh(build_mesh(icosphere(2)).mesh, whole).mesh);
  const TriangleSoup fine = icosphere(5);
  const TriangleBvh on_fine(fine.positions, fine.triangles);
  const auto farthest_interior = [&](const Mesh& m) {
    double d = 0;
    for (std::uint32_t v = 0; v < m.vertex_capacity(); ++v)
      if (!m.is_deleted(VertexId(v)) && !m.is_boundary(VertexId(v)))
        d = std::max(d, on_fine.closest_point(m.position(VertexId(v))).distance);
    return d;
  };
  RemeshOptions o = piece_options();
  o.fit.enabled = false;
  const RemeshResult plain = remesh(build_mesh(half(coarse, 0.3, true)).mesh, o);
  EXPECT_EQ(plain.stats.o_final, 0u);
  EXPECT_GT(farthest_interior(plain.mesh), 0.005);
  o.reference = std::make_shared<const Mesh>(build_mesh(fine).mesh);
  const RemeshResult on = remesh(build_mesh(half(coarse, 0.3, true)).mesh, o);
  EXPECT_EQ(on.stats.o_final, 0u);
  EXPECT_LT(farthest_interior(on.mesh), 1e-9);
}

TEST(Pieces, TheMarginLeavesEdgesNearTheFrozenBoundaryToALaterRun) {
  // The half sphere's zigzag cut, frozen: with a margin, the counts leave out the edges whose midpoint lies
  // within it of a boundary vertex, and every other edge ends inside the interval; the boundary stays.
  const TriangleSoup lower = half(icosphere(4), 0.1, true);
  const Mesh input = build_mesh(lower).mesh;
  RemeshOptions o = piece_options();
  o.fixed_boundary_margin = 0.25;
  const RemeshResult r = remesh(input, o);
  EXPECT_EQ(boundary_positions(r.mesh), boundary_positions(input));
  std::vector<Vec3> rim;
  for (std::uint32_t v = 0; v < r.mesh.vertex_capacity(); ++v)
    if (!r.mesh.is_deleted(VertexId(v)) && r.mesh.is_boundary(VertexId(v))) rim.push_back(r.mesh.position(VertexId(v)));
  std::size_t near_bad = 0, far_bad = 0;
  for (const HalfedgeId h : out_of_interval_edges(r.mesh, o.emin, o.emax)) {
    if (r.mesh.is_boundary(h)) continue;
    const Vec3 mid = 0.5 * (r.mesh.position(r.mesh.from_vertex(h)) + r.mesh.position(r.mesh.to_vertex(h)));
    const bool near = std::any_of(rim.begin(), rim.end(), [&](const Vec3& p) { return (p - mid).norm() <= 0.25; });
    ++(near ? near_bad : far_bad);
  }
  EXPECT_EQ(far_bad, 0u);
  EXPECT_EQ(r.stats.o_final, far_bad);
  EXPECT_GT(near_bad, 0u);  // the margin was in play: edges were left there, and not counted
  // Without the margin every interior edge counts, and the boundary's own are never counted.
  o.fixed_boundary_margin = 0;
  const RemeshResult all = remesh(input, o);
  std::size_t interior_bad = 0;
  for (const HalfedgeId h : out_of_interval_edges(all.mesh, o.emin, o.emax)) interior_bad += !all.mesh.is_boundary(h);
  EXPECT_EQ(all.stats.o_final, interior_bad);
}

TEST(Pieces, AReferenceCannotBeRelaxed) {
  RemeshOptions o = piece_options();
  o.reference = std::make_shared<const Mesh>(build_mesh(icosphere(2)).mesh);
  o.relax_period = 10;
  EXPECT_THROW((void)remesh(build_mesh(icosphere(2)).mesh, o), InputError);
}

}  // namespace
}  // namespace evenmesh
