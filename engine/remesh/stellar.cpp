// StellarOperations of the interval remeshing method (the paper's §3.1; docs/method.md §2.1).
#include "engine/remesh/stellar.h"

#include "engine/core/parallel.h"
#include "engine/ops/collapse.h"
#include "engine/ops/split.h"
#include "engine/remesh/placement.h"
#include "engine/stats/edge_stats.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <span>

namespace evenmesh {
namespace {

enum class Action : std::uint8_t { kDrop, kNothing, kSplit, kCollapse };

struct Candidate {
  VertexId a, b;  // endpoints when the list was built; the edge is looked up again by them
  HalfedgeId h;   // a -> b when the list was built: the answer of that lookup while it still joins them
};

struct Decision {
  Action action = Action::kDrop;
  HalfedgeId h;
};

struct Interval {
  double eimin, eimax, c, target;  // target: the placement length (c or m)
};

bool is_locked(const Mesh& mesh, VertexId v) { return (mesh.vertex_flags(v) & kVertexLocked) != 0; }

class StellarPass {
 public:
  static constexpr std::size_t kWindow = std::size_t(1) << 16;  // candidates per window of a round

  StellarPass(Mesh& mesh, const Interval& iv, const StellarOptions& options, BoundaryMode boundary)
      : mesh_(mesh),
        iv_(iv),
        options_(options),
        boundary_(boundary),
        marked_(mesh.vertex_capacity(), 0),
        lock_(mesh.vertex_capacity(), 0) {}

  void run(std::vector<Candidate> pending, StellarPassStats& stats) {
    std::vector<Decision> decisions, selected;
    std::vector<VertexId> footprints;       // the window's footprints, back to back
    std::vector<std::size_t> footprint_at;  // window entry i uses footprints[footprint_at[i] .. footprint_at[i+1])
    while (!pending.empty()) {
      ++stats.rounds;
      ++round_;
      selected.clear();
      std::size_t kept = 0;
      // The round walks the priority list in windows: nothing changes the mesh before every window has been
      // seen (the selected operations run after the last one), so this selects exactly what one pass over
      // the whole list would, while footprints are only ever held for one window (they were the largest
      // scratch of an iteration: up to ~40 bytes per face in the first iterations of a big mesh).
      for (std::size_t begin = 0; begin < pending.size(); begin += kWindow) {
        const std::size_t end = std::min(pending.size(), begin + kWindow), n = end - begin;
        // A. Re-measure every edge of the window and gather the footprint of its action, in parallel
        //    (count, scan, fill), so that the serial phase B only compares stamps.
        decisions.resize(n);
        footprint_at.assign(n + 1, 0);
        parallel_for(
            std::size_t(0), n,
            [&](std::size_t i) {
              decisions[i] = decide(pending[begin + i]);
              std::size_t count = 0;
              for_each_footprint_vertex(pending[begin + i], decisions[i], [&](VertexId) { ++count; });
              footprint_at[i + 1] = count;
            },
            512);
        for (std::size_t i = 0; i < n; ++i) footprint_at[i + 1] += footprint_at[i];
        footprints.resize(footprint_at.back());
        parallel_for(
            std::size_t(0), n,
            [&](std::size_t i) {
              std::size_t k = footprint_at[i];
              for_each_footprint_vertex(pending[begin + i], decisions[i], [&](VertexId v) { footprints[k++] = v; });
            },
            512);

        // B. Greedy independent set in priority order. Blocked edges stay pending (in order; kept <= the
        //    index being read, so the list compacts in place).
        for (std::size_t i = 0; i < n; ++i) {
          const Decision& d = decisions[i];
          if (d.action == Action::kDrop) continue;
          const std::span<const VertexId> footprint(footprints.data() + footprint_at[i],
                                                    footprint_at[i + 1] - footprint_at[i]);
          const bool blocked =
              std::any_of(footprint.begin(), footprint.end(), [&](VertexId v) { return lock_[v.idx()] == round_; });
          if (blocked) {
            pending[kept++] = pending[begin + i];
            continue;
          }
          if (d.action == Action::kNothing) continue;
          for (VertexId v : footprint) lock_[v.idx()] = round_;
          selected.push_back(d);
        }
      }

      // C. Run the selected operations; ids of new elements by prefix sum over the splits.
      apply(selected, stats);
      pending.resize(kept);
    }
  }

 private:
  /// Calls push(v) for each vertex of the footprint of the decided action (none for a dropped edge).
  template <class Sink>
  void for_each_footprint_vertex(const Candidate& cand, const Decision& d, Sink&& push) const {
    switch (d.action) {
      case Action::kDrop:
        return;
      case Action::kNothing:
        push(cand.a);
        push(cand.b);
        return;
      case Action::kSplit:
        split_footprint(mesh_, d.h, push);
        return;
      case Action::kCollapse:
        collapse_footprint(mesh_, d.h, push);
        return;
    }
  }

  Decision decide(const Candidate& cand) const {
    Decision d;
    if (mesh_.is_deleted(cand.a) || mesh_.is_deleted(cand.b)) return d;
    if (marked_[cand.a.idx()] && marked_[cand.b.idx()]) return d;
    // The listed halfedge is the edge's (the only halfedge from a to b) as long as it still joins them;
    // otherwise the edge is looked up again, and may be gone.
    const bool listed = !mesh_.is_deleted(cand.h) && mesh_.from_vertex(cand.h) == cand.a &&
                        mesh_.to_vertex(cand.h) == cand.b;
    const HalfedgeId h = listed ? cand.h : mesh_.find_edge(cand.a, cand.b);
    if (!h.valid()) return d;
    d.h = h;
    const double len = edge_length(mesh_, h);
    d.action = Action::kNothing;
    if (len > iv_.eimax) {
      if (boundary_ != BoundaryMode::kFixed || !mesh_.is_boundary(h)) d.action = Action::kSplit;
    } else if (len < iv_.eimin) {
      if (boundary_ != BoundaryMode::kFixed || !(mesh_.is_boundary(cand.a) || mesh_.is_boundary(cand.b)))
        d.action = Action::kCollapse;
    }
    return d;
  }

  void apply(const std::vector<Decision>& selected, StellarPassStats& stats) {
    // Allocation for the splits, in priority order.
    std::vector<SplitIds> ids(selected.size());
    std::uint32_t new_vertices = 0, new_faces = 0;
    for (std::size_t s = 0; s < selected.size(); ++s) {
      const Decision& d = selected[s];
      if (d.action != Action::kSplit) continue;
      ids[s].vertex = VertexId(new_vertices++);
      ids[s].face0 = FaceId(new_faces);
      new_faces += std::uint32_t(split_new_faces(mesh_, d.h));
      if (!mesh_.is_boundary(d.h)) ids[s].face1 = FaceId(new_faces - 1);
    }
    const std::uint32_t first_vertex = mesh_.add_vertices(new_vertices).idx();
    const std::uint32_t first_face = mesh_.add_faces(new_faces).idx();
    marked_.resize(mesh_.vertex_capacity(), 0);
    lock_.resize(mesh_.vertex_capacity(), 0);
    for (SplitIds& s : ids) {
      if (!s.vertex.valid()) continue;
      s.vertex = VertexId(s.vertex.idx() + first_vertex);
      s.face0 = FaceId(s.face0.idx() + first_face);
      if (s.face1.valid()) s.face1 = FaceId(s.face1.idx() + first_face);
    }

    std::atomic<std::size_t> collapses{0}, rejected{0};
    parallel_for(
        std::size_t(0), selected.size(),
        [&](std::size_t s) {
          const Decision& d = selected[s];
          if (d.action == Action::kSplit) {
            do_split(d.h, ids[s]);
          } else if (do_collapse(d.h)) {
            collapses.fetch_add(1, std::memory_order_relaxed);
          } else {
            rejected.fetch_add(1, std::memory_order_relaxed);
          }
        },
        64);
    stats.splits += new_vertices;
    stats.collapses += collapses.load();
    stats.rejected_collapses += rejected.load();
    mesh_.account_deleted(std::uint32_t(collapses.load()), std::uint32_t(removed_faces_.exchange(0)));
  }

  void do_split(HalfedgeId h, const SplitIds& ids) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const VertexId c = mesh_.opposite_vertex(h);
    const HalfedgeId o = mesh_.opposite(h);
    const VertexId d = o.valid() ? mesh_.opposite_vertex(o) : VertexId();
    const Vec3 pa = mesh_.position(a), pb = mesh_.position(b);
    double t = 0.5;
    if (options_.placement == PlacementSearch::kOptimal) {
      std::array<Vec3, 4> nb{pa, pb, mesh_.position(c), d.valid() ? mesh_.position(d) : Vec3::Zero()};
      t = optimal_segment_parameter(pa, pb, std::span<const Vec3>(nb.data(), d.valid() ? 4 : 3), iv_.target);
    }
    const VertexId v = split_edge(mesh_, h, pa + t * (pb - pa), ids);
    marked_[v.idx()] = 1;
    marked_[a.idx()] = marked_[b.idx()] = 1;
    if (options_.marking == MarkPolicy::kChangedStars) {  // kSplitEndpoints leaves c and d free
      marked_[c.idx()] = 1;
      if (d.valid()) marked_[d.idx()] = 1;
    }
  }

  /// Chooses the direction and position, checks legality and guards, collapses. False if rejected.
  bool do_collapse(HalfedgeId h) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const bool lock_a = is_locked(mesh_, a), lock_b = is_locked(mesh_, b);
    if (lock_a && lock_b) return false;
    // Curves (the boundary and the features) are collapsed only along themselves: an edge between two curve
    // vertices must be a curve edge, and a curve vertex survives a collapse with a vertex off its curve
    // where it is; so does a locked vertex with a free one. Along a feature, a corner survives where it
    // is. (Along the boundary both endpoints are pinned and the placement rule decides, as it always has.)
    const bool pin_a = mesh_.on_curve(a) || lock_a, pin_b = mesh_.on_curve(b) || lock_b;
    const bool curve_edge = mesh_.is_curve_edge(h), boundary_halfedge = mesh_.is_boundary(h);
    if (pin_a && pin_b && !curve_edge) return false;  // a shortcut across or between curves
    const bool feature_corner = pin_a && pin_b && !boundary_halfedge && (lock_a || lock_b);
    HalfedgeId hc = h;  // oriented so that the survivor is to_vertex(hc)
    bool fixed_position = false;
    if (pin_a != pin_b || feature_corner) {
      if (pin_a != pin_b ? pin_a : lock_a) {
        if (boundary_halfedge) return false;  // cannot reorient a boundary halfedge; only locks reach here
        hc = mesh_.opposite(h);
      }
      fixed_position = true;
    }
    const bool boundary_edge = mesh_.is_boundary(hc);
    if (!can_collapse(mesh_, hc)) return false;

    const VertexId removed = mesh_.from_vertex(hc), survivor = mesh_.to_vertex(hc);
    Vec3 p = mesh_.position(survivor);
    if (!fixed_position) {
      const Vec3 pa = mesh_.position(removed), pb = mesh_.position(survivor);
      double t = 0.5;
      if (options_.placement == PlacementSearch::kOptimal) {
        auto& nb = scratch_.local();
        gather_merged_neighbors(removed, survivor, nb);
        t = optimal_segment_parameter(pa, pb, nb, iv_.target);
      }
      p = pa + t * (pb - pa);
    }
    if (options_.collapse_geometric_guard &&
        !collapse_keeps_geometry(mesh_, hc, p, 1e-12 * iv_.c * iv_.c, cos_max_turn_))
      return false;
    if (options_.collapse_long_edge_guard && creates_long_edge(removed, survivor, p)) return false;
    if (boundary_edge && creates_long_boundary_edge(hc, p)) return false;

    removed_faces_.fetch_add(std::size_t(collapse_edge_unaccounted(mesh_, hc, p)), std::memory_order_relaxed);
    marked_[survivor.idx()] = 1;
    if (options_.marking != MarkPolicy::kEndpoints)
      mesh_.for_each_neighbor(survivor, [&](VertexId u) { marked_[u.idx()] = 1; });
    return true;
  }

  /// (N(a) ∪ N(b)) \ {a, b}, each vertex once, as positions.
  void gather_merged_neighbors(VertexId a, VertexId b, std::vector<Vec3>& out) const {
    out.clear();
    auto& ids = ids_scratch_.local();
    ids.clear();
    mesh_.for_each_neighbor(a, [&](VertexId u) {
      if (u != b) ids.push_back(u);
    });
    const std::size_t na = ids.size();
    mesh_.for_each_neighbor(b, [&](VertexId u) {
      if (u != a && std::find(ids.begin(), ids.begin() + std::ptrdiff_t(na), u) == ids.begin() + std::ptrdiff_t(na))
        ids.push_back(u);
    });
    for (VertexId u : ids) out.push_back(mesh_.position(u));
  }

  /// Whether collapsing the boundary halfedge h to p leaves a boundary edge longer than eimax. Without this
  /// a small hole's loop that needs n edges could drop to n - 1 that are all too long (and a loop of three
  /// cannot be split back by the enforcement without a new interior vertex).
  bool creates_long_boundary_edge(HalfedgeId h, const Vec3& p) const {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    bool long_edge = false;
    // The boundary edges that continue the loop before a and after b: they end at p after the collapse.
    mesh_.for_each_outgoing(a, [&](HalfedgeId g) {
      const HalfedgeId in = Mesh::prev(g);
      if (in != h && mesh_.is_boundary(in) && (mesh_.position(mesh_.from_vertex(in)) - p).norm() > iv_.eimax)
        long_edge = true;
    });
    mesh_.for_each_outgoing(b, [&](HalfedgeId g) {
      if (g != h && mesh_.is_boundary(g) && (mesh_.position(mesh_.to_vertex(g)) - p).norm() > iv_.eimax)
        long_edge = true;
    });
    return long_edge;
  }

  bool creates_long_edge(VertexId a, VertexId b, const Vec3& p) const {
    bool long_edge = false;
    auto check = [&](VertexId u) {
      if (u != a && u != b && (mesh_.position(u) - p).norm() > iv_.eimax) long_edge = true;
      return !long_edge;
    };
    mesh_.for_each_neighbor(a, check);
    if (!long_edge) mesh_.for_each_neighbor(b, check);
    return long_edge;
  }

  Mesh& mesh_;
  const Interval iv_;
  const StellarOptions& options_;
  const BoundaryMode boundary_;
  const double cos_max_turn_ =
      options_.collapse_max_turn_deg < 180 ? std::cos(options_.collapse_max_turn_deg * std::numbers::pi / 180) : -1;
  std::vector<std::uint8_t> marked_;  // written by selected operations inside their own footprints only
  std::vector<std::uint32_t> lock_;   // round stamp of the operation that locked the vertex
  std::uint32_t round_ = 0;
  std::atomic<std::size_t> removed_faces_{0};
  mutable tbb::enumerable_thread_specific<std::vector<Vec3>> scratch_;
  mutable tbb::enumerable_thread_specific<std::vector<VertexId>> ids_scratch_;
};

/// The priority list: out-of-interval edges sorted by the configured priority, ties by edge index.
std::vector<Candidate> build_list(const Mesh& mesh, const Interval& iv, EdgePriority priority) {
  std::vector<std::uint32_t> edges = parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t hi) {
    const HalfedgeId h(hi);
    if (mesh.is_deleted(h) || !mesh.is_edge_representative(h)) return false;
    const double len = edge_length(mesh, h);
    return len < iv.eimin || len > iv.eimax;
  });
  struct Keyed {  // 16 bytes (the first iterations of a big mesh list millions of edges)
    double key;   // descending within a group
    std::uint32_t edge;
    std::int32_t group;  // ascending
  };
  std::vector<Keyed> keyed(edges.size());
  parallel_for(std::size_t(0), edges.size(), [&](std::size_t i) {
    const HalfedgeId h(edges[i]);
    const double len = edge_length(mesh, h);
    Keyed k{0.0, edges[i], 0};
    switch (priority) {
      case EdgePriority::kRelativeDeviation:
        k.key = std::abs(len - iv.c) / iv.c;
        break;
      // Long edges longest first, then short edges shortest first.
      case EdgePriority::kLongFirst:
        k = len > iv.eimax ? Keyed{len, edges[i], 0} : Keyed{-len, edges[i], 1};
        break;
      case EdgePriority::kIndex:
        break;
    }
    keyed[i] = k;
  });
  edges = {};  // the keys carry the edges: freed before the sort and the list
  tbb::parallel_sort(keyed.begin(), keyed.end(), [](const Keyed& x, const Keyed& y) {
    if (x.group != y.group) return x.group < y.group;
    return x.key != y.key ? x.key > y.key : x.edge < y.edge;
  });
  std::vector<Candidate> list(keyed.size());
  parallel_for(std::size_t(0), keyed.size(), [&](std::size_t i) {
    const HalfedgeId h(keyed[i].edge);
    list[i] = {mesh.from_vertex(h), mesh.to_vertex(h), h};
  });
  return list;
}

}  // namespace

StellarPassStats stellar_operations(Mesh& mesh, double emin, double emax, const StellarOptions& options,
                                    BoundaryMode boundary, double mean_hint) {
  StellarPassStats stats;
  const double m = 0.5 * (emin + emax), half = 0.5 * (emax - emin);
  // c = min(2·mi, m) is m as soon as 2·mi > m: a hint a millionth above that bound decides it exactly.
  const bool at_m = mean_hint > 0 && 2 * mean_hint > m * (1 + 1e-6);
  stats.mean_edge = at_m ? mean_hint : mean_edge_length(mesh);
  stats.center = at_m ? m : std::min(2 * stats.mean_edge, m);
  stats.eimin = std::max(stats.center - half, 0.0);
  stats.eimax = stats.center + half;
  const Interval iv{stats.eimin, stats.eimax, stats.center,
                    options.placement_target == PlacementTarget::kIntermediate ? stats.center : m};
  std::vector<Candidate> list = build_list(mesh, iv, options.priority);
  stats.candidates = list.size();
  StellarPass pass(mesh, iv, options, boundary);
  pass.run(std::move(list), stats);
  return stats;
}

}  // namespace evenmesh
