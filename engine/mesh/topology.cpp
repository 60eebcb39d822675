#include "engine/mesh/topology.h"

#include <algorithm>
#include <numeric>

namespace evenmesh {

std::vector<std::vector<HalfedgeId>> boundary_loops(const Mesh& mesh) {
  std::vector<std::vector<HalfedgeId>> loops;
  std::vector<char> done(mesh.halfedge_capacity(), 0);
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    HalfedgeId h(hi);
    if (done[hi] || mesh.is_deleted(h) || !mesh.is_boundary(h)) continue;
    auto& loop = loops.emplace_back();
    // The boundary halfedge leaving to_vertex(h) is that vertex's stored halfedge (Mesh invariant).
    while (!done[h.idx()]) {
      done[h.idx()] = 1;
      loop.push_back(h);
      h = mesh.halfedge(mesh.to_vertex(h));
    }
  }
  return loops;
}

std::vector<std::uint32_t> face_components(const Mesh& mesh, std::uint32_t* count) {
  std::vector<std::uint32_t> label(mesh.face_capacity(), kInvalidIndex);
  std::vector<std::uint32_t> stack;
  std::uint32_t n = 0;
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    if (mesh.is_deleted(FaceId(f)) || label[f] != kInvalidIndex) continue;
    label[f] = n;
    stack.assign(1, f);
    while (!stack.empty()) {
      const std::uint32_t g = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const HalfedgeId o = mesh.opposite(Mesh::halfedge(FaceId(g), i));
        if (!o.valid()) continue;
        const std::uint32_t nb = Mesh::face(o).idx();
        if (label[nb] == kInvalidIndex) {
          label[nb] = n;
          stack.push_back(nb);
        }
      }
    }
    ++n;
  }
  if (count) *count = n;
  return label;
}

TopologySummary summarize_topology(const Mesh& mesh) {
  TopologySummary s;
  std::uint32_t ncomp = 0;
  const auto label = face_components(mesh, &ncomp);
  s.components = ncomp;
  std::vector<long long> v(ncomp, 0), e(ncomp, 0), f(ncomp, 0), b(ncomp, 0);
  for (std::uint32_t fi = 0; fi < mesh.face_capacity(); ++fi) {
    if (label[fi] == kInvalidIndex) continue;
    ++f[label[fi]];
    for (int i = 0; i < 3; ++i) {
      const HalfedgeId h = Mesh::halfedge(FaceId(fi), i);
      if (mesh.is_edge_representative(h)) ++e[label[fi]];
      if (mesh.is_boundary(h)) ++s.boundary_edges;
      // Count each vertex once, from its stored halfedge.
      const VertexId from = mesh.from_vertex(h);
      if (mesh.halfedge(from) == h) ++v[label[fi]];
    }
  }
  const auto loops = boundary_loops(mesh);
  for (const auto& loop : loops) ++b[label[Mesh::face(loop.front()).idx()]];
  for (std::uint32_t c = 0; c < ncomp; ++c) {
    const long long chi = v[c] - e[c] + f[c];
    s.euler_characteristic += chi;
    s.genus += (2 - chi - b[c]) / 2;
    s.vertices += v[c];
    s.edges += e[c];
    s.faces += f[c];
  }
  s.boundary_loops = loops.size();
  return s;
}

// ---- SmallVertexSet ----------------------------------------------------------------------------------------

void SmallVertexSet::grow() {
  std::vector<std::uint32_t> values;
  values.reserve(used_.size());
  for (std::uint32_t s : used_) values.push_back(table_[s]);
  ++bits_;
  table_.assign(std::size_t(1) << bits_, kInvalidIndex);
  used_.clear();
  for (std::uint32_t v : values) insert(VertexId(v));
}

// ---- NeighborhoodCollector -----------------------------------------------------------------------------------

template <class Neighbors>
void NeighborhoodCollector::expand(Neighbors&& for_each_neighbor, int rings) {
  std::size_t ring_begin = 0;
  for (int r = 1; r <= rings; ++r) {
    const std::size_t ring_end = entries_.size();
    for (std::size_t i = ring_begin; i < ring_end; ++i) {
      for_each_neighbor(entries_[i].vertex, [&](VertexId u) {
        if (mark(u)) entries_.push_back({u, r});
      });
    }
    ring_begin = ring_end;
  }
}

namespace {
auto mesh_rows(const Mesh& mesh) {
  return [&mesh](VertexId v, auto&& fn) { mesh.for_each_neighbor(v, fn); };
}
auto adjacency_rows(const VertexAdjacency& adjacency) {
  return [&adjacency](VertexId v, auto&& fn) {
    for (VertexId u : adjacency.neighbors(v)) fn(u);
  };
}
}  // namespace

std::span<const NeighborhoodCollector::Entry> NeighborhoodCollector::k_ring(const Mesh& mesh, VertexId v, int k) {
  entries_.clear();
  reset_marks();
  mark(v);
  entries_.push_back({v, 0});
  expand(mesh_rows(mesh), k);
  return std::span<const Entry>(entries_).subspan(1);
}

std::span<const NeighborhoodCollector::Entry> NeighborhoodCollector::k_ring(const VertexAdjacency& adjacency,
                                                                            VertexId v, int k) {
  entries_.clear();
  reset_marks();
  mark(v);
  entries_.push_back({v, 0});
  expand(adjacency_rows(adjacency), k);
  return std::span<const Entry>(entries_).subspan(1);
}

const std::vector<NeighborhoodCollector::Entry>& NeighborhoodCollector::edge_star(const Mesh& mesh, HalfedgeId h,
                                                                                  int n) {
  entries_.clear();
  reset_marks();
  auto seed = [&](VertexId v) {
    if (mark(v)) entries_.push_back({v, 0});
  };
  seed(mesh.from_vertex(h));
  seed(mesh.to_vertex(h));
  seed(mesh.opposite_vertex(h));
  if (const HalfedgeId o = mesh.opposite(h); o.valid()) seed(mesh.opposite_vertex(o));
  expand(mesh_rows(mesh), n - 1);
  return entries_;
}

void boundary_neighbors(const Mesh& mesh, VertexId v, VertexId& previous, VertexId& next) {
  const HalfedgeId out = mesh.halfedge(v);
  HalfedgeId last = out;
  while (mesh.ccw_rotated(last).valid()) last = mesh.ccw_rotated(last);
  next = mesh.to_vertex(out);
  previous = mesh.from_vertex(Mesh::prev(last));
}

int feature_neighbors(const Mesh& mesh, VertexId v, VertexId (&ends)[2]) {
  int count = 0;
  mesh.for_each_outgoing(v, [&](HalfedgeId h) {
    if (mesh.halfedge_flags(h) & kEdgeFeature) {
      if (count < 2) ends[count] = mesh.to_vertex(h);
      ++count;
    }
  });
  return count;
}

}  // namespace evenmesh
