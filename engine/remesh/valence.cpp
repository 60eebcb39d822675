// Valence-correcting flips (docs/method.md §2.2).
#include "engine/remesh/valence.h"

#include "engine/core/parallel.h"
#include "engine/ops/flip.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <limits>

namespace evenmesh {
namespace {

class ValencePass {
 public:
  ValencePass(Mesh& mesh, const ValenceOptions& options)
      : mesh_(mesh),
        options_(options),
        valence_(mesh.vertex_capacity(), 0),
        target_(mesh.vertex_capacity(), 6),
        lock_(mesh.vertex_capacity(), 0) {
    parallel_for(
        std::uint32_t(0), mesh.vertex_capacity(),
        [&](std::uint32_t v) {
          if (mesh.is_deleted(VertexId(v))) return;
          valence_[v] = mesh.valence(VertexId(v));
          target_[v] = mesh.is_boundary(VertexId(v)) ? 4 : 6;
          if (options_.fixed_boundary_by_angle && mesh.is_boundary(VertexId(v)) &&
              (mesh.vertex_flags(VertexId(v)) & kVertexLocked))
            target_[v] = boundary_target(VertexId(v));
          if (options_.sector_targets && (mesh.vertex_flags(VertexId(v)) & kVertexFeature)) target_[v] = kBySector;
        },
        2048);
  }

  /// round(θ / 60°) + 1, at least 2, for a boundary vertex whose faces span the angle θ.
  int boundary_target(VertexId v) const {
    const Vec3& p = mesh_.position(v);
    double angle = 0;
    mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
      const Vec3 e0 = mesh_.position(mesh_.to_vertex(h)) - p;
      const Vec3 e1 = mesh_.position(mesh_.to_vertex(Mesh::next(h))) - p;
      angle += std::atan2(e0.cross(e1).norm(), e0.dot(e1));
    });
    return std::max(2, int(std::lround(angle / (std::numbers::pi / 3))) + 1);
  }

  ValencePassStats run() {
    ValencePassStats stats;
    std::vector<char> improving;
    std::vector<std::uint32_t> candidates;
    std::vector<VertexId> touched;  // the quads flipped in the last round
    // The first round looks at every interior edge; each later round only at the edges whose quad touches
    // a quad flipped in the round before, because an edge's verdict depends only on its own quad (valences,
    // stars, positions). This runs the sweeps of the serial rule until no improving flip is left, at most
    // max_sweeps times as many rounds as a serial sweep would need passes.
    std::vector<std::uint32_t> edges =
        parallel_filter(std::uint32_t(0), mesh_.halfedge_capacity(), [&](std::uint32_t hi) {
          const HalfedgeId h(hi);
          return !mesh_.is_deleted(h) && !mesh_.is_boundary(h) && mesh_.is_edge_representative(h);
        });
    const int max_rounds = 16 * options_.max_sweeps;
    while (!edges.empty() && int(stats.rounds) < max_rounds) {
      ++stats.rounds;
      ++round_;
      improving.resize(edges.size());
      parallel_for(
          std::size_t(0), edges.size(), [&](std::size_t i) { improving[i] = evaluate(HalfedgeId(edges[i])); }, 1024);
      // Serial greedy selection over the improving edges only, in edge order; blocked ones are near this
      // round's flips and come back in the next round.
      candidates.clear();
      for (std::size_t i = 0; i < edges.size(); ++i)
        if (improving[i]) candidates.push_back(std::uint32_t(i));
      if (candidates.empty()) break;
      std::vector<HalfedgeId> selected;
      touched.clear();
      for (std::uint32_t i : candidates) {
        const HalfedgeId h(edges[i]);
        const VertexId quad[4] = {mesh_.from_vertex(h), mesh_.to_vertex(h), mesh_.opposite_vertex(h),
                                  mesh_.opposite_vertex(mesh_.opposite(h))};
        if (std::any_of(quad, quad + 4, [&](VertexId v) { return lock_[v.idx()] == round_; })) continue;
        for (VertexId v : quad) {
          lock_[v.idx()] = round_;
          touched.push_back(v);
        }
        selected.push_back(h);
      }
      parallel_for(
          std::size_t(0), selected.size(), [&](std::size_t k) { flip(selected[k]); }, 256);
      stats.flips += selected.size();
      edges = edges_near(touched);
    }
    stats.sweeps = stats.rounds > 0 ? 1 : 0;
    return stats;
  }

 private:
  /// target_ of a feature vertex: its deviation is counted per sector (vertex_deviation).
  static constexpr int kBySector = -1;

  int deviation(int valence, int target) const {
    const int d = valence - target;
    return options_.rule == ValenceRule::kSquared ? d * d : std::abs(d);
  }

  /// The deviation of vertex v from its target with `delta` faces more in the sector of face f (a face at v):
  /// a plain vertex's valence against its target, a feature vertex's faces sector by sector, each sector
  /// (the faces between two consecutive curve edges at v) against the round number of 60° angles it spans
  /// (at least one). A crease across a flat side wants three faces on each side, which the vertex's
  /// valence alone cannot tell from four on one side and two on the other.
  int vertex_deviation(VertexId v, FaceId f, int delta) const {
    const int target = target_[v.idx()];
    if (target != kBySector) return deviation(valence_[v.idx()] + delta, target);
    // Start at a curve edge (the rotation of a boundary vertex starts at its boundary edge).
    HalfedgeId start = mesh_.halfedge(v);
    mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
      if (!mesh_.is_curve_edge(h)) return true;
      start = h;
      return false;
    });
    int total = 0, faces = 0;
    bool narrow = false;
    double angle = 0;
    bool has_f = false;
    const auto close = [&] {
      if (faces == 0) return;
      const int want = std::max(1, int(std::lround(angle / (std::numbers::pi / 3))));
      narrow = narrow || angle < 2 * std::numbers::pi / 3;
      total += deviation(faces + (has_f ? delta : 0), want);
      faces = 0, angle = 0, has_f = false;
    };
    HalfedgeId h = start;
    const Vec3& p = mesh_.position(v);
    do {
      if (h != start && mesh_.is_curve_edge(h)) close();
      const FaceId face = Mesh::face(h);
      const Vec3 e0 = mesh_.position(mesh_.to_vertex(h)) - p;
      const Vec3 e1 = mesh_.position(mesh_.to_vertex(Mesh::next(h))) - p;
      angle += std::atan2(e0.cross(e1).norm(), e0.dot(e1));
      ++faces;
      has_f = has_f || face == f;
      h = mesh_.ccw_rotated(h);
    } while (h.valid() && h != start);
    close();
    // A sector narrower than 120° (at a corner, the tip of a wedge) is left to the valence rule: there a
    // sector's own count pulled faces into the wedge and folded them (fandisk at 1 %).
    if (narrow) return deviation(valence_[v.idx()] + delta, 6);
    return total;
  }

  /// Whether flipping interior edge h (a current representative halfedge) is legal and improving.
  char evaluate(HalfedgeId h) const {
    const VertexId va = mesh_.from_vertex(h), vb = mesh_.to_vertex(h);
    const VertexId vc = mesh_.opposite_vertex(h), vd = mesh_.opposite_vertex(mesh_.opposite(h));
    const FaceId left = Mesh::face(h), right = Mesh::face(mesh_.opposite(h));
    // The flip takes a face from a and b (both of whose sectors hold both faces: h is no curve edge) and
    // gives one to c (in the sector of the left face) and d (of the right one).
    const int ta = target_[va.idx()], tb = target_[vb.idx()], tc = target_[vc.idx()], td = target_[vd.idx()];
    if (ta != kBySector && tb != kBySector && tc != kBySector && td != kBySector) {
      // The common case, without the sector walk: vertex_deviation() of the four valences against their targets.
      const int a = valence_[va.idx()], b = valence_[vb.idx()], c = valence_[vc.idx()], d = valence_[vd.idx()];
      const int before = deviation(a, ta) + deviation(b, tb) + deviation(c, tc) + deviation(d, td);
      const int after = deviation(a - 1, ta) + deviation(b - 1, tb) + deviation(c + 1, tc) + deviation(d + 1, td);
      if (after >= before) return 0;
    } else {
      const int before = vertex_deviation(va, left, 0) + vertex_deviation(vb, left, 0) + vertex_deviation(vc, left, 0) +
                         vertex_deviation(vd, right, 0);
      const int after = vertex_deviation(va, left, -1) + vertex_deviation(vb, left, -1) +
                        vertex_deviation(vc, left, 1) + vertex_deviation(vd, right, 1);
      if (after >= before) return 0;
    }
    const std::uint32_t a = va.idx(), b = vb.idx(), c = vc.idx(), d = vd.idx();
    if (options_.min_new_length > 0 || options_.max_new_length < std::numeric_limits<double>::infinity()) {
      const double len = (mesh_.position(VertexId(c)) - mesh_.position(VertexId(d))).norm();
      if (len < options_.min_new_length || len > options_.max_new_length) return 0;
    }
    if (!can_flip(mesh_, h)) return 0;
    if (options_.geometric_guard) {
      const double scale = (mesh_.position(VertexId(a)) - mesh_.position(VertexId(b))).squaredNorm();
      if (!flip_keeps_geometry(mesh_, h, 1e-12 * scale)) return 0;
    }
    if (options_.max_turn_deg < 180 && flip_adds_fold(mesh_, h, cos_max_turn_)) return 0;
    return 1;
  }

  /// Interior edges (representatives, ascending, unique) whose quad contains one of `vertices`: the edges at
  /// each vertex and the edges opposite it in its faces. Each is marked once, then the marked ones are listed
  /// in ascending order: for many vertices by marking in parallel and scanning all marks (a sort of the
  /// millions of duplicate ids took longer than the flips themselves), for few by sorting the marked ones.
  std::vector<std::uint32_t> edges_near(const std::vector<VertexId>& vertices) {
    if (near_.size() != mesh_.halfedge_capacity()) near_.assign(mesh_.halfedge_capacity(), 0);
    const auto for_each_near_edge = [&](VertexId v, auto&& fn) {
      mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
        for (HalfedgeId e : {h, Mesh::next(h)})
          if (!mesh_.is_boundary(e)) fn(mesh_.edge(e).idx());
      });
    };
    std::vector<std::uint32_t> out;
    if (vertices.size() * 12 * 32 > near_.size()) {
      parallel_for(
          std::size_t(0), vertices.size(),
          [&](std::size_t i) {
            for_each_near_edge(vertices[i], [&](std::uint32_t id) {
              std::atomic_ref<std::uint8_t>(near_[id]).store(1, std::memory_order_relaxed);
            });
          },
          1024);
      out = parallel_filter(std::uint32_t(0), std::uint32_t(near_.size()),
                            [&](std::uint32_t e) { return near_[e] != 0; });
      parallel_for(
          std::size_t(0), out.size(), [&](std::size_t k) { near_[out[k]] = 0; }, 8192);
      return out;
    }
    out.reserve(vertices.size() * 8);
    for (VertexId v : vertices)
      for_each_near_edge(v, [&](std::uint32_t id) {
        if (near_[id]) return;
        near_[id] = 1;
        out.push_back(id);
      });
    std::sort(out.begin(), out.end());
    for (std::uint32_t id : out) near_[id] = 0;
    return out;
  }

  void flip(HalfedgeId h) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const VertexId c = mesh_.opposite_vertex(h), d = mesh_.opposite_vertex(mesh_.opposite(h));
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
  std::uint32_t round_ = 0;
  double cos_max_turn_ = std::cos(options_.max_turn_deg * std::numbers::pi / 180);
  std::vector<std::uint8_t> near_;  // per halfedge: marked by edges_near(); all 0 between calls
};

}  // namespace

ValencePassStats correct_valence(Mesh& mesh, const ValenceOptions& options) { return ValencePass(mesh, options).run(); }

}  // namespace evenmesh
