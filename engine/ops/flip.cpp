#include "engine/ops/flip.h"

#include "engine/geometry/triangle.h"

#include <cmath>

namespace evenmesh {

bool can_flip(const Mesh& mesh, HalfedgeId h) {
  const HalfedgeId o = mesh.opposite(h);
  if (!o.valid()) return false;
  if (mesh.halfedge_flags(h) & kEdgeFeature) return false;
  const VertexId c = mesh.opposite_vertex(h), d = mesh.opposite_vertex(o);
  if (c == d) return false;
  return !mesh.find_edge(c, d).valid();
}

namespace {

/// The corners of the quad of interior halfedge h: a -> b is h, c and d are opposite it in its face and in
/// the opposite face.
struct FlipQuad {
  const Vec3 &a, &b, &c, &d;
  FlipQuad(const Mesh& mesh, HalfedgeId h)
      : a(mesh.position(mesh.from_vertex(h))),
        b(mesh.position(mesh.to_vertex(h))),
        c(mesh.position(mesh.opposite_vertex(h))),
        d(mesh.position(mesh.opposite_vertex(mesh.opposite(h)))) {}
};

}  // namespace

bool flip_keeps_geometry(const Mesh& mesh, HalfedgeId h, double min_area) {
  const auto [a, b, c, d] = FlipQuad(mesh, h);
  const Vec3 mean = triangle_normal(a, b, c) + triangle_normal(b, a, d);
  const Vec3 n0 = area_vector2(d, b, c), n1 = area_vector2(c, a, d);
  const double min_area2 = 2 * min_area;
  return n0.norm() >= min_area2 && n1.norm() >= min_area2 && n0.dot(mean) > 0 && n1.dot(mean) > 0;
}

bool flip_adds_fold(const Mesh& mesh, HalfedgeId h, double cos_max) {
  const HalfedgeId o = mesh.opposite(h);
  const auto [a, b, c, d] = FlipQuad(mesh, h);
  const Vec3 old_abc = area_vector2(a, b, c), old_bad = area_vector2(b, a, d);
  const Vec3 new_dbc = area_vector2(d, b, c), new_cad = area_vector2(c, a, d);
  if (turns_more(new_dbc, new_cad, cos_max) && !turns_more(old_abc, old_bad, cos_max)) return true;
  // The outer edges: b-c and c-a bordered abc, a-d and d-b bordered bad; after the flip b-c and d-b border
  // dbc, c-a and a-d border cad.
  const struct {
    HalfedgeId outer;
    const Vec3* before;
    const Vec3* after;
  } sides[4] = {{Mesh::next(h), &old_abc, &new_dbc},
                {Mesh::prev(h), &old_abc, &new_cad},
                {Mesh::next(o), &old_bad, &new_cad},
                {Mesh::prev(o), &old_bad, &new_dbc}};
  for (const auto& side : sides) {
    const HalfedgeId beyond = mesh.opposite(side.outer);
    if (!beyond.valid()) continue;
    const Vec3 n = area_vector2(mesh.position(mesh.from_vertex(beyond)), mesh.position(mesh.to_vertex(beyond)),
                                mesh.position(mesh.opposite_vertex(beyond)));
    if (edge_folds(*side.before, n, *side.after, n, cos_max, (mesh.halfedge_flags(side.outer) & kEdgeFeature) != 0))
      return true;
  }
  return false;
}

void flip_footprint(const Mesh& mesh, HalfedgeId h, std::vector<VertexId>& out) {
  out.push_back(mesh.from_vertex(h));
  out.push_back(mesh.to_vertex(h));
  out.push_back(mesh.opposite_vertex(h));
  out.push_back(mesh.opposite_vertex(mesh.opposite(h)));
}

void flip_edge(Mesh& mesh, HalfedgeId h) {
  const HalfedgeId o = mesh.opposite(h);
  const HalfedgeId n0 = Mesh::next(h), p0 = Mesh::prev(h);  // b->c, c->a
  const HalfedgeId n1 = Mesh::next(o), p1 = Mesh::prev(o);  // a->d, d->b
  const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
  const VertexId c = mesh.from_vertex(p0), d = mesh.from_vertex(p1);
  const HalfedgeId outer_ca = mesh.opposite(p0), outer_db = mesh.opposite(p1);
  const std::uint8_t flags_ca = mesh.halfedge_flags(p0), flags_db = mesh.halfedge_flags(p1);

  // (a, b, c) becomes (d, b, c) in the same corner slots: h = d->b, n0 = b->c (unchanged), p0 = c->d.
  // (b, a, d) becomes (c, a, d):                          o = c->a, n1 = a->d (unchanged), p1 = d->c.
  mesh.set_from_vertex(h, d);
  mesh.set_from_vertex(o, c);
  mesh.link_opposite(p0, p1);
  mesh.link_opposite(h, outer_db);
  mesh.link_opposite(o, outer_ca);
  mesh.set_halfedge_flags(h, flags_db);
  mesh.set_halfedge_flags(o, flags_ca);
  mesh.set_halfedge_flags(p0, 0);
  mesh.set_halfedge_flags(p1, 0);

  if (mesh.halfedge(a) == h) mesh.set_halfedge(a, n1);
  if (mesh.halfedge(b) == o) mesh.set_halfedge(b, n0);
  if (mesh.halfedge(c) == p0) mesh.set_halfedge(c, o);
  if (mesh.halfedge(d) == p1) mesh.set_halfedge(d, h);
}

}  // namespace evenmesh
