// Valence-correcting flips (ALGORITHM.md §4.3).
#include "engine/remesh/valence.h"

#include "engine/core/parallel.h"
#include "engine/ops/flip.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace evenmesh {
namespace {

struct Pending {
  VertexId a, b;
  HalfedgeId h;  // a->b when the entry was made; looked up again if the faces changed since
};

class ValencePass {
 public:
  ValencePass(Mesh& mesh, const ValenceOptions& options)
      : mesh_(mesh), options_(options), valence_(mesh.vertex_capacity(), 0), target_(mesh.vertex_capacity(), 6),
        lock_(mesh.vertex_capacity(), 0) {
    parallel_for(std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t v) {
      if (mesh.is_deleted(VertexId(v))) return;
      valence_[v] = mesh.valence(VertexId(v));
      target_[v] = mesh.is_boundary(VertexId(v)) ? 4 : 6;
    }, 2048);
  }

  ValencePassStats run() {
    ValencePassStats stats;
    std::vector<Pending> pending;
    std::vector<char> improving;
    std::vector<HalfedgeId> selected;  // by value: pending is compacted in place while selecting
    std::vector<std::uint32_t> edges;
    std::vector<std::uint8_t> dirty(mesh_.vertex_capacity(), 0);
    for (int sweep = 0; sweep < options_.max_sweeps; ++sweep) {
      ++stats.sweeps;
      if (sweep == 0) {
        edges = parallel_filter(std::uint32_t(0), mesh_.halfedge_capacity(), [&](std::uint32_t hi) {
          const HalfedgeId h(hi);
          return !mesh_.is_deleted(h) && !mesh_.is_boundary(h) && mesh_.is_edge_representative(h);
        });
      } else {
        // Only edges whose quad touches a vertex changed by the previous sweep can have become improving:
        // an edge's verdict depends only on its quad's valences and stars. Skipping the others is exact.
        edges = edges_near_dirty(dirty);
      }
      std::fill(dirty.begin(), dirty.end(), 0);
      pending.resize(edges.size());
      parallel_for(std::size_t(0), edges.size(), [&](std::size_t i) {
        const HalfedgeId h(edges[i]);
        pending[i] = {mesh_.from_vertex(h), mesh_.to_vertex(h), h};
      });
      std::size_t flips_this_sweep = 0;
      while (!pending.empty()) {
        ++stats.rounds;
        ++round_;
        improving.resize(pending.size());
        parallel_for(std::size_t(0), pending.size(), [&](std::size_t i) { improving[i] = evaluate(pending[i]); }, 1024);
        selected.clear();
        std::size_t kept = 0;
        for (std::size_t i = 0; i < pending.size(); ++i) {
          const Pending& p = pending[i];
          if (!p.h.valid()) continue;  // gone
          const VertexId quad[4] = {p.a, p.b, mesh_.opposite_vertex(p.h), mesh_.opposite_vertex(mesh_.opposite(p.h))};
          if (std::any_of(quad, quad + 4, [&](VertexId v) { return lock_[v.idx()] == round_; })) {
            pending[kept++] = p;
            continue;
          }
          if (!improving[i]) continue;
          for (VertexId v : quad) lock_[v.idx()] = round_;
          selected.push_back(p.h);
        }
        parallel_for(std::size_t(0), selected.size(), [&](std::size_t s) { flip(selected[s], dirty); }, 256);
        flips_this_sweep += selected.size();
        pending.resize(kept);
      }
      stats.flips += flips_this_sweep;
      if (flips_this_sweep == 0) break;
    }
    return stats;
  }

 private:
  int deviation(int valence, int target) const {
    const int d = valence - target;
    return options_.rule == ValenceRule::kSquared ? d * d : std::abs(d);
  }

  /// Refreshes p.h (invalid if the edge is gone) and says whether flipping it is legal and improving.
  char evaluate(Pending& p) const {
    if (p.h.valid() && (mesh_.is_deleted(p.h) || mesh_.from_vertex(p.h) != p.a || mesh_.to_vertex(p.h) != p.b))
      p.h = mesh_.find_halfedge(p.a, p.b);
    if (!p.h.valid() || mesh_.is_boundary(p.h)) {
      p.h = HalfedgeId();
      return 0;
    }
    const HalfedgeId h = p.h;
    const std::uint32_t a = p.a.idx(), b = p.b.idx();
    const std::uint32_t c = mesh_.opposite_vertex(h).idx(), d = mesh_.opposite_vertex(mesh_.opposite(h)).idx();
    const int before = deviation(valence_[a], target_[a]) + deviation(valence_[b], target_[b]) +
                       deviation(valence_[c], target_[c]) + deviation(valence_[d], target_[d]);
    const int after = deviation(valence_[a] - 1, target_[a]) + deviation(valence_[b] - 1, target_[b]) +
                      deviation(valence_[c] + 1, target_[c]) + deviation(valence_[d] + 1, target_[d]);
    if (after >= before) return 0;
    if (options_.min_new_length > 0 || options_.max_new_length < std::numeric_limits<double>::infinity()) {
      const double len = (mesh_.position(VertexId(c)) - mesh_.position(VertexId(d))).norm();
      if (len < options_.min_new_length || len > options_.max_new_length) return 0;
    }
    if (!can_flip(mesh_, h)) return 0;
    if (options_.geometric_guard) {
      const double scale = (mesh_.position(p.a) - mesh_.position(p.b)).squaredNorm();
      if (!flip_keeps_geometry(mesh_, h, 1e-12 * scale)) return 0;
    }
    return 1;
  }

  /// Interior edges (representatives, ascending) with a dirty endpoint or a dirty opposite vertex: every
  /// halfedge of a face with a dirty corner. Flags then a parallel filter, so no sort is needed.
  std::vector<std::uint32_t> edges_near_dirty(const std::vector<std::uint8_t>& dirty) {
    edge_flag_.assign(mesh_.halfedge_capacity(), 0);
    parallel_for(std::uint32_t(0), mesh_.face_capacity(), [&](std::uint32_t f) {
      if (mesh_.is_deleted(FaceId(f))) return;
      const FaceId face(f);
      if (!dirty[mesh_.face_vertex(face, 0).idx()] && !dirty[mesh_.face_vertex(face, 1).idx()] &&
          !dirty[mesh_.face_vertex(face, 2).idx()])
        return;
      // Each face flags only its own halfedges (no shared writes); the filter looks at both twins.
      for (int i = 0; i < 3; ++i) edge_flag_[3 * f + i] = 1;
    }, 4096);
    return parallel_filter(std::uint32_t(0), mesh_.halfedge_capacity(), [&](std::uint32_t hi) {
      const HalfedgeId h(hi);
      if (mesh_.is_deleted(h) || mesh_.is_boundary(h) || !mesh_.is_edge_representative(h)) return false;
      return edge_flag_[hi] != 0 || edge_flag_[mesh_.opposite(h).idx()] != 0;
    });
  }

  void flip(HalfedgeId h, std::vector<std::uint8_t>& dirty) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const VertexId c = mesh_.opposite_vertex(h), d = mesh_.opposite_vertex(mesh_.opposite(h));
    for (VertexId v : {a, b, c, d}) dirty[v.idx()] = 1;  // the quads of one round are disjoint: no race
    flip_edge(mesh_, h);
    --valence_[a.idx()];
    --valence_[b.idx()];
    ++valence_[c.idx()];
    ++valence_[d.idx()];
  }

  Mesh& mesh_;
  const ValenceOptions& options_;
  std::vector<int> valence_;
  std::vector<int> target_;
  std::vector<std::uint32_t> lock_;
  std::vector<std::uint8_t> edge_flag_;  // per halfedge, for edges_near_dirty
  std::uint32_t round_ = 0;
};

}  // namespace

ValencePassStats correct_valence(Mesh& mesh, const ValenceOptions& options) {
  return ValencePass(mesh, options).run();
}

}  // namespace evenmesh
