#include "engine/ops/split.h"

namespace evenmesh {

namespace {

// Splits one side: face f = (a, b, c) with h = a->b becomes (a, v, c) and new face g = (v, b, c).
// Returns g's halfedge v->b, whose twin the caller sets (the other side's b->v, or none on a boundary).
HalfedgeId split_side(Mesh& mesh, HalfedgeId h, VertexId v, FaceId g) {
  const HalfedgeId n = Mesh::next(h);  // b->c, becomes v->c
  const VertexId b = mesh.to_vertex(h), c = mesh.opposite_vertex(h);
  const HalfedgeId outer = mesh.opposite(n);  // c->b in the neighbouring face (or none)
  const std::uint8_t outer_flags = mesh.halfedge_flags(n);

  mesh.set_from_vertex(n, v);
  mesh.set_face_vertices(g, v, b, c);
  const HalfedgeId g_vb = Mesh::halfedge(g, 0), g_bc = Mesh::halfedge(g, 1), g_cv = Mesh::halfedge(g, 2);
  mesh.link_opposite(g_bc, outer);
  mesh.link_opposite(g_cv, n);
  mesh.set_halfedge_flags(g_bc, outer_flags);
  mesh.set_halfedge_flags(n, 0);
  mesh.set_halfedge_flags(g_cv, 0);
  mesh.set_halfedge_flags(g_vb, mesh.halfedge_flags(h));

  if (mesh.halfedge(b) == n) mesh.set_halfedge(b, g_bc);  // keeps b's boundary halfedge if it was b->c
  return g_vb;
}

}  // namespace

VertexId split_edge(Mesh& mesh, HalfedgeId h, const Vec3& p, const SplitIds& ids) {
  const HalfedgeId o = mesh.opposite(h);
  const VertexId b = mesh.to_vertex(h);
  const VertexId v = ids.vertex;
  mesh.position(v) = p;
  // The middle of a feature edge lies on the feature curve (both halves keep the edge's flags).
  mesh.set_vertex_flags(v, (mesh.halfedge_flags(h) & kEdgeFeature) ? std::uint8_t(kVertexFeature) : std::uint8_t(0));

  const HalfedgeId g0_vb = split_side(mesh, h, v, ids.face0);
  if (!o.valid()) {
    mesh.link_opposite(g0_vb, HalfedgeId());  // a boundary halfedge
    mesh.set_halfedge(v, g0_vb);              // v->b is v's boundary halfedge
    return v;
  }
  // The other side: o = b->a in (b, a, d). Rename its corner b to v: o becomes v->a, and the new face is
  // (b, v, d), built by split_side on prev(o) = d->b seen from the face's other corner.
  const HalfedgeId po = Mesh::prev(o);  // d->b, becomes d->v
  const VertexId d = mesh.from_vertex(po);
  const HalfedgeId outer = mesh.opposite(po);  // b->d in the neighbouring face (or none)
  const std::uint8_t outer_flags = mesh.halfedge_flags(po);
  const bool b_used_o = mesh.halfedge(b) == o;

  mesh.set_from_vertex(o, v);
  const FaceId g1 = ids.face1;
  mesh.set_face_vertices(g1, b, v, d);
  const HalfedgeId g_bv = Mesh::halfedge(g1, 0), g_vd = Mesh::halfedge(g1, 1), g_db = Mesh::halfedge(g1, 2);
  mesh.link_opposite(g_bv, g0_vb);
  mesh.link_opposite(g_vd, po);
  mesh.link_opposite(g_db, outer);
  mesh.set_halfedge_flags(g_bv, mesh.halfedge_flags(h));
  mesh.set_halfedge_flags(g_vd, 0);
  mesh.set_halfedge_flags(po, 0);
  mesh.set_halfedge_flags(g_db, outer_flags);

  if (b_used_o) mesh.set_halfedge(b, g_bv);
  if (mesh.halfedge(d) == po && !outer.valid()) mesh.set_halfedge(d, g_db);  // d->b was d's boundary halfedge
  mesh.set_halfedge(v, o);                                                   // v->a; v is interior
  return v;
}

VertexId split_edge(Mesh& mesh, HalfedgeId h, const Vec3& p) {
  SplitIds ids;
  ids.vertex = mesh.add_vertices(1);
  ids.face0 = mesh.add_faces(std::uint32_t(split_new_faces(mesh, h)));
  if (!mesh.is_boundary(h)) ids.face1 = FaceId(ids.face0.idx() + 1);
  return split_edge(mesh, h, p, ids);
}

}  // namespace evenmesh
