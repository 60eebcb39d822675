#include "engine/mesh/validate.h"

#include <algorithm>
#include <sstream>

namespace evenmesh {
namespace {

class Recorder {
 public:
  explicit Recorder(ValidationReport& r) : r_(r) {}
  template <class... Args>
  void operator()(const Args&... args) {
    if (r_.num_problems++ >= ValidationReport::kMaxProblems) return;
    std::ostringstream os;
    (os << ... << args);
    r_.problems.push_back(os.str());
  }

 private:
  ValidationReport& r_;
};

}  // namespace

std::string ValidationReport::to_string() const {
  std::ostringstream os;
  for (const auto& p : problems) os << p << '\n';
  if (num_problems > problems.size()) os << "... and " << num_problems - problems.size() << " more\n";
  return os.str();
}

ValidationReport validate(const Mesh& mesh) {
  ValidationReport report;
  Recorder fail(report);
  const std::uint32_t nv = mesh.vertex_capacity(), nf = mesh.face_capacity();

  std::uint32_t dead_vertices = 0, dead_faces = 0;
  for (std::uint32_t v = 0; v < nv; ++v) dead_vertices += mesh.is_deleted(VertexId(v));
  for (std::uint32_t f = 0; f < nf; ++f) dead_faces += mesh.is_deleted(FaceId(f));
  if (nv - dead_vertices != mesh.num_vertices())
    fail("live vertex count ", mesh.num_vertices(), " but ", nv - dead_vertices, " vertices are not deleted");
  if (nf - dead_faces != mesh.num_faces())
    fail("live face count ", mesh.num_faces(), " but ", nf - dead_faces, " faces are not deleted");

  // Outgoing halfedges per vertex, counted from the corners.
  std::vector<std::uint32_t> outgoing(nv, 0);
  bool corners_ok = true;
  for (std::uint32_t f = 0; f < nf; ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    VertexId c[3];
    for (int i = 0; i < 3; ++i) {
      c[i] = mesh.face_vertex(FaceId(f), i);
      if (!c[i].valid() || c[i].idx() >= nv) {
        fail("face ", f, " corner ", i, " has invalid vertex ", c[i].idx());
        corners_ok = false;
      } else if (mesh.is_deleted(c[i])) {
        fail("face ", f, " uses deleted vertex ", c[i].idx());
      } else {
        ++outgoing[c[i].idx()];
      }
    }
    if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0])
      fail("face ", f, " repeats a vertex (", c[0].idx(), ", ", c[1].idx(), ", ", c[2].idx(), ")");
  }
  if (!corners_ok) return report;  // navigation below would read out of bounds

  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (mesh.is_deleted(h)) continue;
    const HalfedgeId o = mesh.opposite(h);
    if (!o.valid()) continue;
    if (o.idx() >= mesh.halfedge_capacity()) {
      fail("halfedge ", hi, " has out-of-range opposite ", o.idx());
      continue;
    }
    if (o == h || mesh.is_deleted(o)) {
      fail("halfedge ", hi, " has ", o == h ? "itself" : "a deleted halfedge", " as opposite (", o.idx(), ")");
      continue;
    }
    if (mesh.opposite(o) != h)
      fail("opposite of halfedge ", hi, " is ", o.idx(), " whose opposite is ", mesh.opposite(o).idx());
    if (mesh.from_vertex(o) != mesh.to_vertex(h) || mesh.to_vertex(o) != mesh.from_vertex(h))
      fail("halfedge ", hi, " (", mesh.from_vertex(h).idx(), "->", mesh.to_vertex(h).idx(), ") and its opposite ",
           o.idx(), " (", mesh.from_vertex(o).idx(), "->", mesh.to_vertex(o).idx(), ") do not join the same vertices");
    if (mesh.halfedge_flags(h) != mesh.halfedge_flags(o)) fail("edge flags differ on halfedges ", hi, " and ", o.idx());
  }
  if (report.num_problems > 0) return report;  // rotations below assume consistent twins

  std::vector<VertexId> ring;
  for (std::uint32_t vi = 0; vi < nv; ++vi) {
    const VertexId v(vi);
    if (mesh.is_deleted(v)) continue;
    const HalfedgeId h0 = mesh.halfedge(v);
    if (!h0.valid()) {
      if (outgoing[vi] > 0) fail("vertex ", vi, " is used by ", outgoing[vi], " faces but has no halfedge");
      continue;
    }
    if (h0.idx() >= mesh.halfedge_capacity() || mesh.is_deleted(h0) || mesh.from_vertex(h0) != v) {
      fail("vertex ", vi, " has halfedge ", h0.idx(), " that is not a live outgoing halfedge of it");
      continue;
    }
    std::uint32_t visited = 0;
    bool boundary = false;
    HalfedgeId h = h0;
    do {
      if (++visited > outgoing[vi]) break;
      if (mesh.is_boundary(mesh.prev(h))) boundary = true;
      h = mesh.ccw_rotated(h);
    } while (h.valid() && h != h0);
    if (visited != outgoing[vi])
      fail("vertex ", vi, " is not one fan: rotation visits ", visited, " of its ", outgoing[vi], " faces");
    if (boundary && !mesh.is_boundary(h0))
      fail("boundary vertex ", vi, " has interior halfedge ", h0.idx(), " instead of its boundary halfedge");

    ring.clear();
    mesh.for_each_neighbor(v, [&](VertexId u) { ring.push_back(u); });
    std::sort(ring.begin(), ring.end());
    if (std::adjacent_find(ring.begin(), ring.end()) != ring.end())
      fail("vertex ", vi, " is joined to vertex ", std::adjacent_find(ring.begin(), ring.end())->idx(),
           " by more than one edge");
  }
  return report;
}

}  // namespace evenmesh
