#include "engine/mesh/build.h"

#include "engine/core/disjoint_sets.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <numeric>
#include <sstream>

namespace evenmesh {
namespace {

/// Vertex -> incident faces, as compressed rows (count, scan, fill). Faces are listed in ascending order.
/// Counted and filled in parallel (relaxed atomic increments), then each row is sorted, so the rows do not
/// depend on the thread count.
struct VertexFaces {
  std::vector<std::uint32_t> offsets;  // V+1
  PodVector<std::uint32_t> faces;

  VertexFaces(std::size_t num_vertices, std::span<const Triangle> triangles, const std::vector<char>& use) {
    offsets.assign(num_vertices + 1, 0);
    const auto nf = std::uint32_t(triangles.size());
    parallel_for(
        std::uint32_t(0), nf,
        [&](std::uint32_t f) {
          if (use[f])
            for (std::uint32_t v : triangles[f])
              std::atomic_ref(offsets[v + 1]).fetch_add(1, std::memory_order_relaxed);
        },
        8192);
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    faces.resize(offsets.back());
    PodVector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
    parallel_for(
        std::uint32_t(0), nf,
        [&](std::uint32_t f) {
          if (use[f])
            for (std::uint32_t v : triangles[f])
              faces[std::atomic_ref(cursor[v]).fetch_add(1, std::memory_order_relaxed)] = f;
        },
        8192);
    parallel_for(
        std::size_t(0), num_vertices,
        [&](std::size_t v) { std::sort(faces.begin() + offsets[v], faces.begin() + offsets[v + 1]); }, 8192);
  }

  [[nodiscard]] std::span<const std::uint32_t> of(std::uint32_t v) const {
    return {faces.data() + offsets[v], faces.data() + offsets[v + 1]};
  }
};

/// Corner of v in t, or -1.
int corner_of(const Triangle& t, std::uint32_t v) {
  for (int i = 0; i < 3; ++i)
    if (t[i] == v) return i;
  return -1;
}

/// Calls link(h, o) for every halfedge h = 3f + i whose edge (t_f[i], t_f[i+1]) is traversed the other way by
/// halfedge o = 3g + j (the first such in g's ascending order; there is one at most on a manifold), in
/// parallel over the faces.
template <class Link>
void for_each_twin(const VertexFaces& vf, std::span<const Triangle> tris, Link&& link) {
  parallel_for(
      std::uint32_t(0), std::uint32_t(tris.size()),
      [&](std::uint32_t f) {
        for (int i = 0; i < 3; ++i) {
          const std::uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
          for (std::uint32_t g : vf.of(b)) {
            const int cb = corner_of(tris[g], b);
            if (tris[g][(cb + 1) % 3] == a) {
              link(3 * f + std::uint32_t(i), 3 * g + std::uint32_t(cb));
              break;
            }
          }
        }
      },
      4096);
}

struct EdgeCensus {
  std::uint32_t same = 0;      // faces traversing a->b (including the asking face)
  std::uint32_t reverse = 0;   // faces traversing b->a
  std::uint32_t min_face = 0;  // smallest face index on the edge
};

/// Counts the faces on edge {a, b}, looking only at the faces around a.
EdgeCensus census(const VertexFaces& vf, std::span<const Triangle> tris, std::uint32_t a, std::uint32_t b) {
  EdgeCensus c;
  c.min_face = kInvalidIndex;
  for (std::uint32_t g : vf.of(a)) {
    const Triangle& t = tris[g];
    const int i = corner_of(t, a);
    if (t[(i + 1) % 3] == b) {
      ++c.same;
    } else if (t[(i + 2) % 3] == b) {
      ++c.reverse;
    } else {
      continue;
    }
    c.min_face = std::min(c.min_face, g);
  }
  return c;
}

/// Marks faces with a repeated index (use = 0) and later copies of the same vertex set (use = 0).
void mark_unusable_faces(SoupView soup, SoupReport& report, std::vector<char>& use) {
  const auto& tris = soup.triangles;
  const auto nf = std::uint32_t(tris.size());
  use.assign(tris.size(), 1);
  for (std::uint32_t f : parallel_filter(std::uint32_t(0), nf, [&](std::uint32_t f) {
         const auto& [a, b, c] = tris[f];
         return a == b || b == c || c == a;
       })) {
    use[f] = 0;
    report.repeated_index_faces.add(f);
  }
  // Duplicates share their smallest vertex, so comparing within that vertex's face list finds them all. A
  // face is a later copy exactly when an earlier usable face has its vertex set (the first copy is never
  // dropped), which each face can decide on its own: in parallel.
  const VertexFaces vf(soup.positions.size(), tris, use);
  auto sorted = [&](std::uint32_t f) {
    Triangle t = tris[f];
    std::sort(t.begin(), t.end());
    return t;
  };
  for (std::uint32_t f : parallel_filter(std::uint32_t(0), nf, [&](std::uint32_t f) {
         if (!use[f]) return false;
         const Triangle key = sorted(f);
         for (std::uint32_t g : vf.of(key[0])) {
           if (g >= f) break;
           if (sorted(g) == key) return true;  // every listed face is usable
         }
         return false;
       })) {
    use[f] = 0;
    report.duplicate_faces.add(f);
  }
}

void analyze_topology(SoupView soup, const std::vector<char>& use, SoupReport& report) {
  const auto& tris = soup.triangles;
  const std::size_t nv = soup.positions.size();
  const VertexFaces vf(nv, tris, use);

  // Each corner's edge is classified in parallel (the census is the costly part); the counts, sets and
  // defect lists are then gathered in face order, as a serial loop would.
  enum EdgeKind : std::uint8_t { kNotFirst, kInterior, kBoundary, kNonManifold, kInconsistent };
  const auto nf = std::uint32_t(tris.size());
  PodVector<std::uint8_t> kind(3 * std::size_t(nf));
  parallel_for(
      std::uint32_t(0), nf,
      [&](std::uint32_t f) {
        for (int i = 0; i < 3; ++i) {
          std::uint8_t& k = kind[3 * std::size_t(f) + std::size_t(i)];
          k = kNotFirst;
          if (!use[f]) continue;
          const EdgeCensus c = census(vf, tris, tris[f][i], tris[f][(i + 1) % 3]);
          if (c.min_face != f) continue;  // count each undirected edge once, from its first face
          const std::uint32_t total = c.same + c.reverse;
          k = total == 1 ? kBoundary : total > 2 ? kNonManifold : c.same == 2 ? kInconsistent : kInterior;
        }
      },
      4096);
  DisjointSets boundary_sets(nv);
  std::vector<char> on_boundary(nv, 0);
  std::vector<char> on_non_manifold_edge(nv, 0);
  for (std::uint32_t f = 0; f < nf; ++f) {
    for (int i = 0; i < 3; ++i) {
      const std::uint8_t k = kind[3 * std::size_t(f) + std::size_t(i)];
      if (k == kNotFirst) continue;
      const std::uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
      ++report.edges;
      if (k == kBoundary) {
        ++report.boundary_edges;
        boundary_sets.unite(a, b);
        on_boundary[a] = on_boundary[b] = 1;
      } else if (k == kNonManifold) {
        report.non_manifold_edges.add(f);
        on_non_manifold_edge[a] = on_non_manifold_edge[b] = 1;
      } else if (k == kInconsistent) {
        report.inconsistent_edges.add(f);
      }
    }
  }
  kind = {};
  for (std::uint32_t v = 0; v < nv; ++v)
    if (on_boundary[v] && boundary_sets.find(v) == v) ++report.boundary_loops;

  // A vertex is manifold when its link (the edges opposite to it) is one path or one cycle: no edge at
  // v carries more than two faces, and the faces around v are connected through shared edges.
  const auto non_manifold_vertex = [&](std::uint32_t v) {
    const auto fs = vf.of(v);
    if (fs.empty()) return false;
    bool manifold = !on_non_manifold_edge[v];
    if (manifold && fs.size() > 1) {
      // Local union-find over the fan: faces sharing an edge (v, x) are joined.
      std::array<std::uint32_t, 64> local_parent{};
      std::vector<std::uint32_t> big_parent;
      std::uint32_t* parent = local_parent.data();
      if (fs.size() > local_parent.size()) {
        big_parent.resize(fs.size());
        parent = big_parent.data();
      }
      for (std::uint32_t i = 0; i < fs.size(); ++i) parent[i] = i;
      auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      std::size_t groups = fs.size();
      for (std::uint32_t i = 0; i < fs.size(); ++i) {
        const Triangle& ti = tris[fs[i]];
        const int ci = corner_of(ti, v);
        const std::uint32_t xi[2] = {ti[(ci + 1) % 3], ti[(ci + 2) % 3]};
        for (std::uint32_t j = i + 1; j < fs.size(); ++j) {
          const Triangle& tj = tris[fs[j]];
          if (corner_of(tj, xi[0]) < 0 && corner_of(tj, xi[1]) < 0) continue;
          const std::uint32_t ri = find(i), rj = find(j);
          if (ri != rj) {
            parent[std::max(ri, rj)] = std::min(ri, rj);
            --groups;
          }
        }
      }
      manifold = groups == 1;
    }
    return !manifold;
  };
  for (std::uint32_t v : parallel_filter(std::uint32_t(0), std::uint32_t(nv), non_manifold_vertex))
    report.non_manifold_vertices.add(v);

  DisjointSets components(nv);
  for (std::size_t f = 0; f < tris.size(); ++f)
    if (use[f]) {
      components.unite(tris[f][0], tris[f][1]);
      components.unite(tris[f][0], tris[f][2]);
    }
  for (std::uint32_t v = 0; v < nv; ++v)
    if (!vf.of(v).empty() && components.find(v) == v) ++report.components;
}

/// Flips faces so that every edge with two faces is traversed in opposite directions. Breadth-first over
/// each component from its smallest face, which keeps that face's orientation. Returns the number of
/// flipped faces; throws InputError for a non-orientable component.
std::size_t reorient(std::vector<Triangle>& tris, const std::vector<char>& use, std::size_t nv,
                     const std::string& what) {
  const VertexFaces vf(nv, tris, use);
  std::vector<char> visited(tris.size(), 0);
  std::vector<std::uint32_t> queue;
  std::size_t flipped = 0;
  for (std::uint32_t seed = 0; seed < tris.size(); ++seed) {
    if (!use[seed] || visited[seed]) continue;
    visited[seed] = 1;
    queue.assign(1, seed);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const std::uint32_t f = queue[qi];
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t a = tris[f][i], b = tris[f][(i + 1) % 3];
        for (std::uint32_t g : vf.of(a)) {
          if (g == f) continue;
          const int ca = corner_of(tris[g], a);
          const bool same = tris[g][(ca + 1) % 3] == b, reverse = tris[g][(ca + 2) % 3] == b;
          if (!same && !reverse) continue;
          if (!visited[g]) {
            visited[g] = 1;
            if (same) {
              std::swap(tris[g][1], tris[g][2]);
              ++flipped;
            }
            queue.push_back(g);
          } else if (same) {
            throw TopologyError(what + ": the surface is not orientable (face " + std::to_string(g) +
                                " cannot be oriented consistently with face " + std::to_string(f) + ")");
          }
        }
      }
    }
  }
  return flipped;
}

void describe(std::ostringstream& os, const char* name, const DefectCount& d, const char* ids) {
  if (d.count == 0) return;
  os << (os.tellp() > 0 ? "; " : "") << d.count << ' ' << name << " (first " << ids << ':';
  for (std::uint32_t id : d.first) os << ' ' << id;
  os << ')';
}

}  // namespace

namespace {

/// analyze_soup(), also handing back which faces are usable (mark_unusable_faces()), so that build_mesh()
/// does not mark them a second time.
SoupReport analyze_soup(SoupView soup, std::vector<char>& use) {
  SoupReport report;
  report.vertices = soup.positions.size();
  report.faces = soup.triangles.size();
  const auto nv = std::uint32_t(soup.positions.size());
  const auto nf = std::uint32_t(soup.triangles.size());

  EVENMESH_CHECK(parallel_filter(std::uint32_t(0), nf,
                                 [&](std::uint32_t f) {
                                   const Triangle& t = soup.triangles[f];
                                   return std::max({t[0], t[1], t[2]}) >= nv;
                                 })
                     .empty(),
                 "soup index out of range");
  std::vector<char> referenced(nv, 0);
  parallel_for(
      std::uint32_t(0), nf,
      [&](std::uint32_t f) {
        for (std::uint32_t v : soup.triangles[f]) std::atomic_ref(referenced[v]).store(1, std::memory_order_relaxed);
      },
      8192);
  for (std::uint32_t v : parallel_filter(std::uint32_t(0), nv, [&](std::uint32_t v) { return !referenced[v]; }))
    report.unreferenced_vertices.add(v);
  // Min and max are exact, so the chunked reduction gives the serial loop's box.
  struct Box {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  };
  const Box box = deterministic_reduce<Box>(
      std::uint32_t(0), nv, Box{},
      [&](Box& b, std::uint32_t v) {
        if (referenced[v]) {
          b.lo = b.lo.cwiseMin(soup.positions[v]);
          b.hi = b.hi.cwiseMax(soup.positions[v]);
        }
      },
      [](Box a, const Box& b) {
        a.lo = a.lo.cwiseMin(b.lo);
        a.hi = a.hi.cwiseMax(b.hi);
        return a;
      });
  report.bbox_diagonal = report.unreferenced_vertices.count < soup.positions.size() ? (box.hi - box.lo).norm() : 0.0;

  const double area_floor = 1e-12 * report.bbox_diagonal * report.bbox_diagonal;
  for (std::uint32_t f : parallel_filter(std::uint32_t(0), nf, [&](std::uint32_t f) {
         const auto& [a, b, c] = soup.triangles[f];
         const Vec3& pa = soup.positions[a];
         return 0.5 * (soup.positions[b] - pa).cross(soup.positions[c] - pa).norm() <= area_floor;
       }))
    report.zero_area_faces.add(f);

  mark_unusable_faces(soup, report, use);
  analyze_topology(soup, use, report);
  return report;
}

}  // namespace

SoupReport analyze_soup(SoupView soup) {
  std::vector<char> use;
  return analyze_soup(soup, use);
}

std::string describe_defects(const SoupReport& r) {
  std::ostringstream os;
  describe(os, "non-manifold edges", r.non_manifold_edges, "faces");
  describe(os, "non-manifold vertices", r.non_manifold_vertices, "vertices");
  describe(os, "inconsistently oriented edges", r.inconsistent_edges, "faces");
  describe(os, "faces with a repeated vertex", r.repeated_index_faces, "faces");
  describe(os, "duplicate faces", r.duplicate_faces, "faces");
  return os.str();
}

BuildResult build_mesh(SoupView soup, const BuildOptions& options, const std::string& what) {
  BuildResult result;
  BuildReport& report = result.report;
  std::vector<char> use;
  report.soup = analyze_soup(soup, use);
  const SoupReport& sr = report.soup;

  std::ostringstream problems;
  describe(problems, "non-manifold edges", sr.non_manifold_edges, "faces");
  describe(problems, "non-manifold vertices", sr.non_manifold_vertices, "vertices");
  if (!options.reorient) describe(problems, "inconsistently oriented edges", sr.inconsistent_edges, "faces");
  if (!options.drop_repeated_index_faces)
    describe(problems, "faces with a repeated vertex", sr.repeated_index_faces, "faces");
  if (!options.drop_duplicate_faces) describe(problems, "duplicate faces", sr.duplicate_faces, "faces");
  if (problems.tellp() > 0) throw TopologyError(what + " is not a 2-manifold triangle mesh: " + problems.str());
  if (sr.faces == sr.repeated_index_faces.count + sr.duplicate_faces.count)
    throw InputError(what + " has no usable triangles");

  std::vector<Triangle> tris(soup.triangles.begin(), soup.triangles.end());
  report.dropped_repeated_index_faces = sr.repeated_index_faces.count;
  report.dropped_duplicate_faces = sr.duplicate_faces.count;
  if (sr.inconsistent_edges.count > 0) report.reoriented_faces = reorient(tris, use, soup.positions.size(), what);

  // Stable compaction of vertices (drop the unreferenced) and faces (drop the unusable).
  auto& vmap = result.vertex_map;
  vmap.assign(soup.positions.size(), kInvalidIndex);
  parallel_for(
      std::size_t(0), tris.size(),
      [&](std::size_t f) {
        if (use[f])
          for (std::uint32_t v : tris[f]) std::atomic_ref(vmap[v]).store(0, std::memory_order_relaxed);
      },
      8192);
  std::uint32_t nv = 0;
  for (auto& m : vmap)
    if (m != kInvalidIndex) m = nv++;
  report.dropped_unreferenced_vertices = soup.positions.size() - nv;

  const std::vector<std::uint32_t> kept_faces =
      parallel_filter(std::uint32_t(0), std::uint32_t(tris.size()), [&](std::uint32_t f) { return use[f] != 0; });
  std::vector<Triangle> kept(kept_faces.size());
  parallel_for(
      std::size_t(0), kept.size(),
      [&](std::size_t j) {
        const Triangle& t = tris[kept_faces[j]];
        kept[j] = {vmap[t[0]], vmap[t[1]], vmap[t[2]]};
      },
      8192);
  tris = {};

  Mesh& mesh = result.mesh;
  mesh.reserve(nv, std::uint32_t(kept.size()));
  mesh.add_vertices(nv);
  parallel_for(
      std::size_t(0), soup.positions.size(),
      [&](std::size_t v) {
        if (vmap[v] != kInvalidIndex) mesh.position(VertexId(vmap[v])) = soup.positions[v];
      },
      8192);
  mesh.add_faces(std::uint32_t(kept.size()));
  parallel_for(
      std::uint32_t(0), std::uint32_t(kept.size()),
      [&](std::uint32_t f) {
        mesh.set_face_vertices(FaceId(f), VertexId(kept[f][0]), VertexId(kept[f][1]), VertexId(kept[f][2]));
      },
      8192);

  // Twins: the manifold check guarantees at most one face traversing b->a for every a->b.
  const std::vector<char> all(kept.size(), 1);
  const VertexFaces vf(nv, kept, all);
  for_each_twin(vf, kept, [&](std::uint32_t h, std::uint32_t o) { mesh.link_opposite(HalfedgeId(h), HalfedgeId(o)); });
  parallel_for(std::uint32_t(0), nv, [&](std::uint32_t v) {
    const std::uint32_t f = vf.of(v)[0];
    mesh.set_halfedge(VertexId(v), HalfedgeId(3 * f + corner_of(kept[f], v)));
    mesh.adjust_outgoing_halfedge(VertexId(v));
  });
  return result;
}

std::vector<std::uint32_t> soup_twins(SoupView soup) {
  std::span<const Triangle> tris = soup.triangles;
  const std::vector<char> all(tris.size(), 1);
  const VertexFaces vf(soup.positions.size(), tris, all);
  std::vector<std::uint32_t> twins(3 * tris.size(), kInvalidIndex);
  for_each_twin(vf, tris, [&](std::uint32_t h, std::uint32_t o) { twins[h] = o; });
  return twins;
}

TriangleSoup to_soup(const Mesh& mesh) {
  TriangleSoup soup;
  std::vector<std::uint32_t> vmap(mesh.vertex_capacity(), kInvalidIndex);
  soup.positions.reserve(mesh.num_vertices());
  for (std::uint32_t v = 0; v < mesh.vertex_capacity(); ++v) {
    if (mesh.is_deleted(VertexId(v))) continue;
    vmap[v] = std::uint32_t(soup.positions.size());
    soup.positions.push_back(mesh.position(VertexId(v)));
  }
  soup.triangles.reserve(mesh.num_faces());
  for (std::uint32_t f = 0; f < mesh.face_capacity(); ++f) {
    if (mesh.is_deleted(FaceId(f))) continue;
    soup.triangles.push_back({vmap[mesh.face_vertex(FaceId(f), 0).idx()], vmap[mesh.face_vertex(FaceId(f), 1).idx()],
                              vmap[mesh.face_vertex(FaceId(f), 2).idx()]});
  }
  return soup;
}

}  // namespace evenmesh
