#include "engine/ops/collapse.h"

#include "engine/geometry/triangle.h"

#include <algorithm>
#include <array>

namespace evenmesh {

bool can_collapse(const Mesh& mesh, HalfedgeId h) {
  const HalfedgeId o = mesh.opposite(h);
  const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
  const VertexId c = mesh.opposite_vertex(h);
  const VertexId d = o.valid() ? mesh.opposite_vertex(o) : VertexId();

  if (mesh.is_boundary(Mesh::next(h)) && mesh.is_boundary(Mesh::prev(h))) return false;
  if (o.valid()) {
    if (mesh.is_boundary(Mesh::next(o)) && mesh.is_boundary(Mesh::prev(o))) return false;
    if (c == d) return false;
    if (mesh.is_boundary(a) && mesh.is_boundary(b)) return false;
  }
  if (!mesh.is_boundary(c) && mesh.valence(c) <= 3) return false;
  if (d.valid() && !mesh.is_boundary(d) && mesh.valence(d) <= 3) return false;

  // Link condition. Valences are small, so a fixed buffer holds b's ring; fall back to a walk otherwise.
  std::array<VertexId, 64> ring_b;
  std::size_t nb = 0;
  bool overflow = false;
  mesh.for_each_neighbor(b, [&](VertexId u) {
    if (nb < ring_b.size()) {
      ring_b[nb++] = u;
    } else {
      overflow = true;
    }
  });
  bool ok = true;
  mesh.for_each_neighbor(a, [&](VertexId u) {
    if (u == b || u == c || u == d) return true;
    const bool common = overflow ? mesh.find_edge(u, b).valid()
                                 : std::find(ring_b.begin(), ring_b.begin() + nb, u) != ring_b.begin() + nb;
    if (common) ok = false;
    return ok;
  });
  return ok;
}

bool collapse_keeps_geometry(const Mesh& mesh, HalfedgeId h, const Vec3& p, double min_area, double cos_max_turn) {
  const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);
  const FaceId f0 = Mesh::face(h);
  const HalfedgeId o = mesh.opposite(h);
  const FaceId f1 = o.valid() ? Mesh::face(o) : FaceId();
  const double min_area2 = 2 * min_area;  // compare doubled areas
  bool ok = true;
  auto check = [&](FaceId f) {
    if (f == f0 || f == f1) return true;
    Vec3 old_pos[3], new_pos[3];
    for (int i = 0; i < 3; ++i) {
      const VertexId v = mesh.face_vertex(f, i);
      old_pos[i] = mesh.position(v);
      new_pos[i] = (v == a || v == b) ? p : old_pos[i];
    }
    const Vec3 n_old = area_vector2(old_pos[0], old_pos[1], old_pos[2]);
    const Vec3 n_new = area_vector2(new_pos[0], new_pos[1], new_pos[2]);
    const double area_old = n_old.norm(), area_new = n_new.norm();
    if (area_old >= min_area2) {
      // A face that was proper must stay proper and keep its orientation.
      if (area_new < min_area2 || n_old.dot(n_new) < 0)
        ok = false;
      else if (cos_max_turn > -1 && n_old.dot(n_new) < cos_max_turn * area_old * area_new)
        ok = false;
    }
    return ok;
  };
  mesh.for_each_face(a, check);
  if (ok) mesh.for_each_face(b, check);
  return ok;
}

namespace {

struct RemovedSide {
  HalfedgeId into_b;    // outer halfedge pointing into b after the collapse (or invalid)
  HalfedgeId out_of_b;  // outer halfedge leaving b after the collapse (or invalid)
  VertexId apex;        // the face's vertex opposite the collapsed edge
};

// Removes the face of x (a halfedge on the collapsed edge, endpoints already renamed): its two other edges,
// apex->x_from and x_to->apex, become one edge; their outer halfedges are linked as twins.
RemovedSide remove_side(Mesh& mesh, HalfedgeId x) {
  const HalfedgeId n = Mesh::next(x), p = Mesh::prev(x);
  const HalfedgeId outer_n = mesh.opposite(n);  // apex -> x_to
  const HalfedgeId outer_p = mesh.opposite(p);  // x_from -> apex
  const VertexId apex = mesh.from_vertex(p);
  const std::uint8_t flags = mesh.halfedge_flags(n) | mesh.halfedge_flags(p);
  mesh.link_opposite(outer_n, outer_p);
  if (outer_n.valid()) mesh.set_halfedge_flags(outer_n, flags);
  if (outer_p.valid()) mesh.set_halfedge_flags(outer_p, flags);
  // The apex loses its outgoing halfedge p; give it a live one (legality guarantees one of the outers).
  if (mesh.halfedge(apex) == p) mesh.set_halfedge(apex, outer_n.valid() ? outer_n : Mesh::next(outer_p));
  mesh.mark_deleted(Mesh::face(x));
  // Both endpoints are b now, so the orientation of x decides which outer halfedge enters b.
  return {outer_n, outer_p, apex};
}

}  // namespace

int collapse_edge_unaccounted(Mesh& mesh, HalfedgeId h, const Vec3& p) {
  const HalfedgeId o = mesh.opposite(h);
  const VertexId a = mesh.from_vertex(h), b = mesh.to_vertex(h);

  // Rename a to b on all of a's outgoing halfedges. Rotation reads only opposites, so renaming while
  // walking is safe.
  mesh.for_each_outgoing(a, [&](HalfedgeId x) { mesh.set_from_vertex(x, b); });

  // Side of h = a->b in (a, b, c): outer_n = c->b enters b, outer_p = a->c (now b->c) leaves b.
  const RemovedSide s0 = remove_side(mesh, h);
  HalfedgeId candidates[4] = {s0.out_of_b, HalfedgeId(), s0.into_b, HalfedgeId()};
  VertexId apex1;
  if (o.valid()) {
    // Side of o = b->a in (b, a, d): outer_n = d->a (now d->b) enters b, outer_p = b->d leaves b.
    const RemovedSide s1 = remove_side(mesh, o);
    candidates[1] = s1.out_of_b;
    candidates[3] = s1.into_b;
    apex1 = s1.apex;
  }
  HalfedgeId out;
  for (int i = 0; i < 4 && !out.valid(); ++i) {
    if (!candidates[i].valid()) continue;
    out = i < 2 ? candidates[i] : Mesh::next(candidates[i]);
  }
  mesh.set_halfedge(b, out);
  mesh.adjust_outgoing_halfedge(b);
  mesh.adjust_outgoing_halfedge(s0.apex);
  if (apex1.valid()) mesh.adjust_outgoing_halfedge(apex1);

  mesh.position(b) = p;
  mesh.set_halfedge(a, HalfedgeId());
  mesh.mark_deleted(a);
  return o.valid() ? 2 : 1;
}

VertexId collapse_edge(Mesh& mesh, HalfedgeId h, const Vec3& p) {
  const VertexId b = mesh.to_vertex(h);
  const int faces = collapse_edge_unaccounted(mesh, h, p);
  mesh.account_deleted(1, std::uint32_t(faces));
  return b;
}

}  // namespace evenmesh
