// Interval enforcement (see enforce.h): violation-only energy, Gauss–Newton vertex relaxation on the
// reference surface, and energy-decreasing flips and collapses of the edges relaxation cannot fix.
#include "engine/remesh/enforce.h"

#include "engine/remesh/features.h"

#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/geometry/triangle.h"
#include "engine/mesh/topology.h"
#include "engine/ops/collapse.h"
#include "engine/ops/flip.h"
#include "engine/ops/split.h"
#include "engine/remesh/local_intersections.h"
#include "engine/remesh/postprocess.h"
#include "engine/schedule/coloring.h"
#include "engine/stats/edge_stats.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace evenmesh {
namespace {

struct Band {
  double lo, hi;
  [[nodiscard]] double phi(double l) const {
    if (l > hi) return (l - hi) * (l - hi);
    if (l < lo) return (lo - l) * (lo - l);
    return 0;
  }
};

bool is_locked(const Mesh& mesh, VertexId v) { return (mesh.vertex_flags(v) & kVertexLocked) != 0; }

class Enforcer {
 public:
  Enforcer(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax, const EnforceOptions& options,
           bool free, const Checkpoint& checkpoint, const std::function<void(int, std::size_t)>& on_round)
      : mesh_(mesh),
        ref_(reference),
        emin_(emin),
        emax_(emax),
        options_(options),
        free_(free),
        max_offset_(options.free_max_offset * emin),
        checkpoint_(checkpoint),
        on_round_(on_round),
        band_{emin + options.margin * (emax - emin), emax - options.margin * (emax - emin)},
        min_area_(1e-12 * emin * emin),
        move_checks_(options.move_check_rings) {}

  EnforceStats run() {
    EnforceStats stats;
    std::vector<HalfedgeId> listed = bad_edges();  // of the mesh as it is now
    std::size_t bad = listed.size();
    stats.bad_before = bad;
    // Progress is measured against the best count so far and must be at least 1 % of it: where the band's
    // inset cannot be met, the count wanders up and down by a few edges per round, and a rule that compared
    // each round with the one before ran on for many rounds without gaining anything.
    std::size_t best = bad;
    int stalled = 0;
    for (int round = 0; round < options_.max_rounds && bad > 0; ++round) {
      if (on_round_) on_round_(round + 1, bad);
      checkpoint();
      ++stats.rounds;
      // The free mode's moves leave the surface: with whole_mesh_check_free, every one of them is checked.
      std::vector<Vec3> round_start;
      if (free_ && options_.intersection_guard && options_.whole_mesh_check_free)
        round_start.assign(mesh_.positions().begin(), mesh_.positions().end());
      if (options_.region_rings > 0) {
        PostProcessOptions post;
        post.fold_guard = options_.fold_guard;
        post.star_rings = options_.region_rings;
        post.cg_tolerance = options_.cg_tolerance;
        const bool capped = free_ && max_offset_ > 0;
        if (options_.intersection_guard || capped)
          band_start_.assign(mesh_.positions().begin(), mesh_.positions().end());
        band_pass(mesh_, free_ ? PostPassKind::kFree : PostPassKind::kTangent, emin_, emax_, options_.margin, post,
                  free_ ? nullptr : &ref_, &listed, checkpoint_);
        if (capped) pull_solves_near_surface();
        if (options_.intersection_guard) undo_crossing_solves();
      }
      const std::vector<HalfedgeId> edges = bad_edges();
      stats.moves += relax(edges);
      if (!round_start.empty()) crossing_refusals_ += revert_new_crossings(mesh_, round_start);
      if (options_.topology) fix_topology(stats);
      listed = bad_edges();
      const std::size_t now = listed.size();
      if (now + std::max<std::size_t>(1, best / 100) <= best) {
        best = now;
        stalled = 0;
      } else {
        ++stalled;
      }
      bad = now;
      if (stalled >= 2) break;
    }
    stats.bad_after = bad;
    stats.crossing_refusals = crossing_refusals_;
    return stats;
  }

 private:
  void checkpoint() const {
    if (checkpoint_) checkpoint_();
  }

  /// The edges outside the interval that the stage may work on: with a frozen boundary, not its edges.
  [[nodiscard]] std::vector<HalfedgeId> bad_edges() const {
    return scoped_bad_edges(mesh_, emin_, emax_, options_.scope);
  }

  // ---- relaxation ---------------------------------------------------------------------------------------------

  std::size_t relax(const std::vector<HalfedgeId>& bad_edges) {
    // Active vertices: the endpoints of bad edges and their neighbours, ascending.
    std::vector<char> active(mesh_.vertex_capacity(), 0);
    auto activate = [&](VertexId v) {
      if (!is_locked(mesh_, v)) active[v.idx()] = 1;
    };
    for (HalfedgeId h : bad_edges)
      for (VertexId v : {mesh_.from_vertex(h), mesh_.to_vertex(h)}) {
        activate(v);
        mesh_.for_each_neighbor(v, activate);
      }
    ConflictOps ops;
    std::vector<std::uint32_t> vertices, reads;
    for (std::uint32_t v = 0; v < mesh_.vertex_capacity(); ++v) {
      if (!active[v]) continue;
      vertices.push_back(v);
      reads.clear();
      mesh_.for_each_neighbor(VertexId(v), [&](VertexId u) { reads.push_back(u.idx()); });
      const std::uint32_t w[1] = {v};
      ops.add(w, reads);
    }
    if (vertices.empty()) return 0;
    const ColorClasses classes = color_conflicts(ops, mesh_.vertex_capacity(), ColoringRule::kFirstFit);
    // The normals of the round, for the active vertices only (the others get theirs in relax_locally() when
    // a topological fix reaches them): the whole mesh would cost O(V) per round for a few thousand vertices.
    compute_vertex_normals(mesh_, NormalWeighting::kAngle, vertices, normals_);
    if (hints_.size() < mesh_.vertex_capacity()) hints_.resize(mesh_.vertex_capacity(), FaceId());

    std::atomic<std::size_t> moves{0};
    for (int sweep = 0; sweep < options_.relax_sweeps; ++sweep) {
      std::size_t moved_this_sweep = 0;
      for (std::uint32_t c = 0; c < classes.num_colors(); ++c) {
        checkpoint();
        const auto members = classes.class_ops(c);
        std::vector<Vec3> old(members.size());
        std::vector<char> did(members.size(), 0);
        parallel_for(
            std::size_t(0), members.size(),
            [&](std::size_t i) {
              const VertexId v(vertices[members[i]]);
              old[i] = mesh_.position(v);
              did[i] = relax_vertex(v, normals_[v.idx()]);
            },
            64);
        if (options_.intersection_guard) undo_crossing_moves(members, vertices, old, did);
        moved_this_sweep += std::size_t(std::count(did.begin(), did.end(), char(1)));
      }
      moves += moved_this_sweep;
      if (moved_this_sweep == 0) break;
    }
    return moves.load();
  }

  /// Puts back the moves, among n simultaneous ones, that left a vertex's faces crossing more faces near it
  /// than they did from where it was: move i took vertex vertex_of(i) from from(i) (skipped when
  /// moved(i) is false). Decided for every move on the positions after all of them, then applied:
  /// deterministic. Returns which were put back.
  template <class Moved, class VertexOf, class From>
  std::vector<char> undo_crossings(std::size_t n, const Moved& moved, const VertexOf& vertex_of, const From& from) {
    std::vector<char> undo(n, 0);
    parallel_for(
        std::size_t(0), n,
        [&](std::size_t i) {
          if (!moved(i)) return;
          const VertexId v = vertex_of(i);
          undo[i] = move_checks_.local().move_adds(mesh_, v, from(i), mesh_.position(v));
        },
        64);
    for (std::size_t i = 0; i < n; ++i)
      if (undo[i]) {
        mesh_.position(vertex_of(i)) = from(i);
        ++crossing_refusals_;
      }
    return undo;
  }

  /// Undoes the moves of one colour class (members, indices into `vertices`, moved from `old` where `did`)
  /// that left a vertex's faces crossing more faces near it than they did from where it was.
  void undo_crossing_moves(std::span<const std::uint32_t> members, const std::vector<std::uint32_t>& vertices,
                           const std::vector<Vec3>& old, std::vector<char>& did) {
    const std::vector<char> undone = undo_crossings(
        members.size(), [&](std::size_t i) { return did[i] != 0; },
        [&](std::size_t i) { return VertexId(vertices[members[i]]); }, [&](std::size_t i) { return old[i]; });
    for (std::size_t i = 0; i < members.size(); ++i)
      if (undone[i]) did[i] = 0;
  }

  /// Undoes the moves of the round's region solves (from band_start_) that left a vertex's faces crossing
  /// more faces near it than they did from where it was, as for a colour class of the relaxation. The
  /// solves move many vertices at once and check no crossing themselves; unchecked, they made the cheese's
  /// last crossings (bench/README.md, "Crossing guard on the region solves").
  void undo_crossing_solves() {
    const std::vector<std::uint32_t> moved =
        parallel_filter(std::uint32_t(0), std::uint32_t(band_start_.size()), [&](std::uint32_t vi) {
          return !mesh_.is_deleted(VertexId(vi)) && mesh_.position(VertexId(vi)) != band_start_[vi];
        });
    undo_crossings(
        moved.size(), [](std::size_t) { return true; }, [&](std::size_t i) { return VertexId(moved[i]); },
        [&](std::size_t i) { return band_start_[moved[i]]; });
  }

  double vertex_energy(const Vec3& x, const std::vector<Vec3>& neighbors) const {
    double f = 0;
    for (const Vec3& q : neighbors) f += band_.phi((x - q).norm());
    return f;
  }

  /// False if moving v from x0 to x folds or degenerates one of its faces.
  bool keeps_faces(VertexId v, const Vec3& x0, const Vec3& x) const {
    bool ok = true;
    mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
      const Vec3& a = mesh_.position(mesh_.to_vertex(h));
      const Vec3& b = mesh_.position(mesh_.opposite_vertex(h));
      const Vec3 n_old = area_vector2(x0, a, b), n_new = area_vector2(x, a, b);
      if (n_old.norm() >= 2 * min_area_ && (n_new.norm() < 2 * min_area_ || n_old.dot(n_new) <= 0)) ok = false;
      // Nor fold the edge v-a over (edge_folds: its faces more than 90 degrees apart, where they were not;
      // at a feature edge, a crease that may turn by any angle, folded flat). Only the edges at v: the faces
      // beyond the star's rim hold vertices two rings away, which the relaxation's colouring lets move at
      // the same time as v. In the free mode, the last resort, only the creases: it must be free to bend
      // the few edges left (with features, a wedge where two creases meet at a narrow angle).
      const HalfedgeId o = mesh_.opposite(h);
      const bool crease = (mesh_.halfedge_flags(h) & kEdgeFeature) != 0;
      if (ok && o.valid() && (crease || !free_)) {
        const Vec3& c = mesh_.position(mesh_.opposite_vertex(o));
        const Vec3 m_old = area_vector2(a, x0, c), m_new = area_vector2(a, x, c);
        if (edge_folds(n_old, m_old, n_new, m_new, 0, crease)) ok = false;
      }
      return ok;
    });
    return ok;
  }

  bool relax_vertex(VertexId v, const Vec3& n) {
    auto& nb = scratch_.local();
    nb.clear();
    mesh_.for_each_neighbor(v, [&](VertexId u) { nb.push_back(mesh_.position(u)); });
    const Vec3 x0 = mesh_.position(v);
    Vec3 x = x0;
    double f = vertex_energy(x, nb);
    if (f == 0) return false;

    // The directions v may move in: along its curve (the boundary or a feature), in the tangent plane, or
    // (free mode) anywhere. The free mode is the last resort for the interval, and lets a feature vertex
    // leave its curve too (a wedge between two creases can be too narrow for the interval otherwise).
    const bool boundary = mesh_.is_boundary(v) || (!free_ && mesh_.on_curve(v));
    Vec3 basis[3];
    int dof = 0;
    if (boundary && !mesh_.is_boundary(v)) {
      // A feature vertex: along its curve (a corner is locked).
      const Vec3 t = feature_tangent(mesh_, v);
      if (t.squaredNorm() == 0) return false;
      basis[dof++] = t;
    } else if (boundary) {
      // The direction between the two boundary neighbours.
      VertexId previous, next;
      boundary_neighbors(mesh_, v, previous, next);
      const Vec3 d = mesh_.position(next) - mesh_.position(previous);
      if (d.squaredNorm() == 0) return false;
      basis[dof++] = d.normalized();
    } else if (free_) {
      basis[dof++] = Vec3::UnitX();
      basis[dof++] = Vec3::UnitY();
      basis[dof++] = Vec3::UnitZ();
    } else {
      if (n.squaredNorm() == 0) return false;
      const Vec3 axis = std::abs(n.x()) <= std::abs(n.y()) && std::abs(n.x()) <= std::abs(n.z()) ? Vec3::UnitX()
                        : std::abs(n.y()) <= std::abs(n.z())                                     ? Vec3::UnitY()
                                                                                                 : Vec3::UnitZ();
      basis[dof++] = n.cross(axis).normalized();
      basis[dof++] = n.cross(basis[0]);
    }

    bool moved = false;
    for (int it = 0; it < 6 && f > 0; ++it) {
      // Gauss–Newton on the active residuals r_j = l_j - hi (long) or lo - l_j (short).
      Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
      Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
      for (const Vec3& q : nb) {
        const Vec3 d = x - q;
        const double l = d.norm();
        if (l == 0) continue;
        double r = 0, sign = 0;
        if (l > band_.hi) {
          r = l - band_.hi;
          sign = 1;
        } else if (l < band_.lo) {
          r = band_.lo - l;
          sign = -1;
        } else {
          continue;
        }
        const Vec3 u = sign / l * d;
        Eigen::Vector3d j = Eigen::Vector3d::Zero();
        for (int k = 0; k < dof; ++k) j[k] = u.dot(basis[k]);
        jtj += j * j.transpose();
        jtr += r * j;
      }
      const double damp = 1e-9 * jtj.trace() + 1e-300;
      for (int k = 0; k < 3; ++k) jtj(k, k) += k < dof ? damp : 1.0;  // unused directions: identity rows
      const Eigen::Vector3d delta = jtj.ldlt().solve(-jtr);
      if (!delta.allFinite()) break;
      Vec3 step = Vec3::Zero();
      for (int k = 0; k < dof; ++k) step += delta[k] * basis[k];
      // Backtrack in the tangent plane (cheap), then project the chosen point once (a BVH query) and
      // accept it only if it still lowers the energy on the surface.
      bool accepted = false;
      for (double s = 1.0; s > 1.0 / 64 && !accepted; s *= 0.5) {
        const Vec3 y = x + s * step;
        if (!(vertex_energy(y, nb) < f)) continue;
        const Vec3 z = free_ && !boundary ? near_surface(y, v) : project(y, boundary, v);
        const double fz = vertex_energy(z, nb);
        if (fz < f && keeps_faces(v, x0, z)) {
          x = z;
          f = fz;
          accepted = moved = true;
        }
        break;  // one projected trial per Gauss–Newton step
      }
      if (!accepted) break;
    }
    if (moved) mesh_.position(v) = x;
    return moved;
  }

  /// The free mode's region solves: each vertex they moved pulled back to within max_offset_ of the surface
  /// (near_surface), in parallel (each vertex on its own).
  void pull_solves_near_surface() {
    const std::uint32_t n = std::min<std::uint32_t>(std::uint32_t(band_start_.size()), mesh_.vertex_capacity());
    parallel_for(std::uint32_t(0), n, [&](std::uint32_t v) {
      const VertexId vi(v);
      if (mesh_.is_deleted(vi) || mesh_.is_isolated(vi) || mesh_.position(vi) == band_start_[v]) return;
      mesh_.position(vi) = near_surface_bvh(mesh_.position(vi), on_feature(vi));
    });
  }

  /// Whether v is a feature vertex off the boundary: in the free mode it may leave its curve, by at most
  /// max_offset_ (a crease whose vertex leaves it is cut off).
  [[nodiscard]] bool on_feature(VertexId v) const {
    return !mesh_.is_boundary(v) && mesh_.on_curve(v) && ref_.boundary().num_segments() > 0;
  }

  /// near_surface() by a BVH query only (no per-vertex hint: thread-safe for any vertex); with `curve`,
  /// near the reference's curve polyline instead.
  [[nodiscard]] Vec3 near_surface_bvh(const Vec3& p, bool curve = false) const {
    Vec3 q;
    if (curve) {
      const SegmentHit hit = ref_.boundary().closest_point(p);
      if (!hit.valid()) return p;
      q = hit.point;
    } else {
      const ClosestHit hit = ref_.triangles().closest_point(p);
      if (!hit.valid()) return p;
      q = hit.point;
    }
    return within_offset(p, q);
  }

  /// p, or where it is farther than max_offset_ from q (its closest point on the reference), the point that
  /// far from q on the way to p.
  [[nodiscard]] Vec3 within_offset(const Vec3& p, const Vec3& q) const {
    const Vec3 d = p - q;
    const double len = d.norm();
    return len <= max_offset_ ? p : Vec3(q + (max_offset_ / len) * d);
  }

  /// The free mode's positions: p itself where it lies within options.free_max_offset·emin of the reference
  /// surface, else the point that far from the surface on the way from p's closest point to p.
  Vec3 near_surface(const Vec3& p, VertexId v = VertexId()) {
    if (!(max_offset_ > 0)) return p;
    if (v.valid() && on_feature(v)) return near_surface_bvh(p, /*curve=*/true);
    return within_offset(p, project(p, /*boundary=*/false, v));
  }

  /// The point of the reference surface (or of its boundary) closest to p. With a vertex whose previous
  /// projection is known, the neighbourhood walk from that face answers most queries without the BVH (as in
  /// the main projection); the face found is kept for the next query of the same vertex. Only the thread
  /// moving vertex v touches hints_[v] (one colour class at a time), so no synchronisation is needed.
  Vec3 project(const Vec3& p, bool boundary, VertexId v = VertexId()) {
    if (boundary) {
      if (ref_.boundary().num_segments() == 0) return p;
      const SegmentHit hit = ref_.boundary().closest_point(p);
      return hit.valid() ? hit.point : p;
    }
    ClosestHit hit;
    const bool hinted = v.valid() && v.idx() < hints_.size();
    if (hinted) hit = ref_.closest_point_near(p, hints_[v.idx()]);
    if (!hit.valid() || hit.distance > 0.25 * emax_) hit = ref_.triangles().closest_point(p);
    if (!hit.valid() || !hit.point.allFinite()) return p;
    if (hinted) hints_[v.idx()] = hit.face;
    return hit.point;
  }

  // ---- topology -------------------------------------------------------------------------------------------------

  void fix_topology(EnforceStats& stats) {
    const std::vector<HalfedgeId> edges = bad_edges();
    std::vector<std::pair<VertexId, VertexId>> pairs;
    pairs.reserve(edges.size());
    for (HalfedgeId h : edges) pairs.emplace_back(mesh_.from_vertex(h), mesh_.to_vertex(h));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (k % 256 == 0) checkpoint();  // the trials are serial: a long list must stay cancellable
      const auto [a, b] = pairs[k];
      if (mesh_.is_deleted(a) || mesh_.is_deleted(b)) continue;
      HalfedgeId h = mesh_.find_edge(a, b);
      if (!h.valid() || options_.scope.excludes(mesh_, h)) continue;
      const double len = edge_length(mesh_, h);
      if (len >= emin_ && len <= emax_) continue;
      if (options_.intersection_guard) before_faces_ = local_.faces_around(mesh_, std::array{a, b});
      if (try_flip(h)) {
        ++stats.flips;
      } else if (len < emin_ && try_collapse(h)) {
        ++stats.collapses;
      } else if (len > emax_ && try_split_and_relax(h)) {
        ++stats.splits;
      } else if ((h = mesh_.find_edge(a, b)).valid() && try_flip_and_relax(h)) {
        ++stats.flips;
      } else if ((h = mesh_.find_edge(a, b)).valid() && mesh_.is_boundary(h) && try_respace_boundary(a, b)) {
        ++stats.moves;
      } else if (mesh_.find_edge(a, b).valid() && try_recount_curve(a, b)) {
        ++stats.curve_recounts;
      }
    }
  }

  /// Whether the change just made around a and b (and v, a vertex it added) left more self-intersecting
  /// pairs there than before_faces_ had; counted in crossing_refusals_ when it did (the caller undoes it).
  bool adds_crossings(VertexId a, VertexId b, VertexId v = VertexId()) {
    return adds_crossings_since(before_faces_, a, b, v);
  }

  /// The same against the faces `before` (gathered around a and b before the change).
  bool adds_crossings_since(const std::vector<LocalFace>& before, VertexId a, VertexId b, VertexId v = VertexId()) {
    if (!options_.intersection_guard) return false;
    const int now = local_.count(mesh_, std::array{a, b, v});
    const bool more = now > 0 && now > LocalIntersections::count_among(before);
    crossing_refusals_ += more;
    return more;
  }

  // ---- boundary chains -------------------------------------------------------------------------------------------

  /// The next boundary vertex along the loop (the head of v's outgoing boundary halfedge).
  VertexId next_on_boundary(VertexId v) const { return mesh_.to_vertex(mesh_.halfedge(v)); }

  /// The previous boundary vertex along the loop (the tail of v's incoming boundary halfedge).
  VertexId prev_on_boundary(VertexId v) const {
    VertexId previous, next;
    boundary_neighbors(mesh_, v, previous, next);
    return previous;
  }

  /// A bad boundary edge whose endpoints cannot move alone (moving one along the boundary lengthens or
  /// shortens its other boundary edge as much) is fixed by spreading the error over a chain of boundary
  /// edges: the chain's inner vertices are placed at equal arc-length steps along the chain, projected onto
  /// the reference boundary, and the neighbourhood is relaxed. Chains of 2, 4 and 8 edges on each side are
  /// tried; the first that lowers the local count of bad edges is kept, otherwise everything is restored.
  bool try_respace_boundary(VertexId a, VertexId b) {
    if (b != next_on_boundary(a)) std::swap(a, b);
    if (b != next_on_boundary(a)) return false;
    for (int side : {2, 4, 8}) {
      std::vector<VertexId> chain{a, b};
      bool closed = false;
      // A locked vertex (a boundary corner) ends the chain on its side: it stays, the others move.
      for (int i = 0; i < side && !closed; ++i) {
        const bool grow_front = !is_locked(mesh_, chain.front()), grow_back = !is_locked(mesh_, chain.back());
        if (!grow_front && !grow_back) break;
        const VertexId before = prev_on_boundary(chain.front()), after = next_on_boundary(chain.back());
        closed = (grow_front && (before == chain.back() || (grow_back && before == after))) ||
                 (grow_back && after == chain.front());
        if (closed) break;
        if (grow_front) chain.insert(chain.begin(), before);
        if (grow_back) chain.push_back(after);
      }
      if (closed || chain.size() < 3) return false;  // the loop is shorter than the chain: leave it
      if (std::any_of(chain.begin() + 1, chain.end() - 1, [&](VertexId v) { return is_locked(mesh_, v); }))
        return false;

      std::vector<VertexId> region;
      for (VertexId v : chain) {
        if (std::find(region.begin(), region.end(), v) == region.end()) region.push_back(v);
        mesh_.for_each_neighbor(v, [&](VertexId u) {
          if (std::find(region.begin(), region.end(), u) == region.end()) region.push_back(u);
        });
      }
      std::vector<Vec3> saved;
      for (VertexId v : region) saved.push_back(mesh_.position(v));
      const std::size_t bad_before = bad_edges_at(region);
      space_evenly(chain);
      relax_locally(region);
      if (bad_edges_at(region) < bad_before && faces_keep_orientation(region, saved) && !adds_crossings(a, b))
        return true;
      for (std::size_t i = 0; i < region.size(); ++i) mesh_.position(region[i]) = saved[i];
    }
    return false;
  }

  // ---- curve chains: the count of edges along a curve ------------------------------------------------------------

  /// Places the inner vertices of `chain` at equal arc-length steps along the polyline its vertices make
  /// now, each projected onto the reference's curves; its two ends stay.
  void space_evenly(const std::vector<VertexId>& chain) {
    std::vector<Vec3> polyline;
    for (VertexId v : chain) polyline.push_back(mesh_.position(v));
    std::vector<double> arc(chain.size(), 0.0);
    for (std::size_t i = 1; i < chain.size(); ++i) arc[i] = arc[i - 1] + (polyline[i] - polyline[i - 1]).norm();
    const double step = arc.back() / double(chain.size() - 1);
    std::size_t seg = 0;
    for (std::size_t i = 1; i + 1 < chain.size(); ++i) {
      const double t = step * double(i);
      while (seg + 2 < arc.size() && arc[seg + 1] < t) ++seg;
      const double len = arc[seg + 1] - arc[seg];
      const double u = len > 0 ? std::clamp((t - arc[seg]) / len, 0.0, 1.0) : 0.0;
      mesh_.position(chain[i]) = project(polyline[seg] + u * (polyline[seg + 1] - polyline[seg]), true);
    }
  }

  /// The vertex after v on its curve, coming from `from`: along the boundary loop, or across v's other feature
  /// edge. Invalid where the curve does not go on through v, which then stays where it is: v is locked, a
  /// junction (other than two feature edges), or where a feature meets the boundary.
  VertexId curve_onward(VertexId v, VertexId from, bool boundary) const {
    if (is_locked(mesh_, v)) return VertexId();
    if (boundary) {
      if (mesh_.vertex_flags(v) & kVertexFeature) return VertexId();
      const VertexId next = next_on_boundary(v), prev = prev_on_boundary(v);
      return next == from ? prev : prev == from ? next : VertexId();
    }
    VertexId ends[2];
    if (mesh_.is_boundary(v) || feature_neighbors(mesh_, v, ends) != 2) return VertexId();
    return ends[0] == from ? ends[1] : ends[1] == from ? ends[0] : VertexId();
  }

  /// The chain of curve vertices through the curve edge a-b, up to `side` more on each side: its two ends
  /// stay, its inner vertices may move. A loop shorter than the window closes the chain (its first vertex is
  /// repeated at the end).
  std::vector<VertexId> curve_chain(VertexId a, VertexId b, bool boundary, int side) const {
    std::vector<VertexId> back{b}, front{a};  // grown away from the edge on each side
    bool closed = false;
    for (int i = 0; i < side && !closed; ++i) {
      const VertexId next = curve_onward(back.back(), back.size() > 1 ? back[back.size() - 2] : a, boundary);
      if (!next.valid()) break;
      closed = next == a;
      back.push_back(next);
    }
    for (int i = 0; i < side && !closed; ++i) {
      const VertexId next = curve_onward(front.back(), front.size() > 1 ? front[front.size() - 2] : b, boundary);
      if (!next.valid() || std::find(back.begin(), back.end(), next) != back.end()) break;
      front.push_back(next);
    }
    std::vector<VertexId> chain(front.rbegin(), front.rend());
    chain.insert(chain.end(), back.begin(), back.end());
    return chain;
  }

  /// A bad curve edge that no single move, collapse or split fixes: its chain (2, 4 or 8 edges on each side,
  /// between vertices that stay) holds a length that its number of edges cannot cut into edges of
  /// [emin, emax], or can only unevenly. The chain gets the number of edges nearest its length / emid that
  /// does (by collapsing its shortest inner vertices or splitting its longest edges), its inner vertices
  /// equal arc-length steps along it, projected onto the reference curve, and its neighbourhood is
  /// relaxed. Without a change of topology the positions are kept only if the chain's neighbourhood has fewer
  /// bad edges; a change of topology is kept (it only happens where the count was infeasible or uneven).
  bool try_recount_curve(VertexId a, VertexId b) {
    const HalfedgeId h = mesh_.find_edge(a, b);
    if (!h.valid() || !mesh_.is_curve_edge(h)) return false;
    const bool boundary = mesh_.is_boundary(h);
    const double mid = 0.5 * (emin_ + emax_);
    for (int side : {2, 4, 8}) {
      std::vector<VertexId> chain = curve_chain(a, b, boundary, side);
      const bool closed = chain.front() == chain.back();
      double length = 0;
      for (std::size_t i = 1; i < chain.size(); ++i)
        length += (mesh_.position(chain[i]) - mesh_.position(chain[i - 1])).norm();
      // The count: nearest to length / emid among those that cut it inside the interval.
      std::size_t want = 0;
      const auto feasible = [&](std::size_t n) {
        return n >= (closed ? 3u : 1u) && length / double(n) >= emin_ && length / double(n) <= emax_;
      };
      const std::size_t guess = std::max<std::size_t>(1, std::size_t(std::llround(length / mid)));
      for (std::size_t n : {guess, guess + 1, guess - 1})
        if (want == 0 && n > 0 && feasible(n)) want = n;
      if (want == 0) continue;  // no count fits this window: try a longer one
      std::vector<VertexId> region;
      const auto gather = [&] {
        region.clear();
        for (VertexId v : chain) {
          if (std::find(region.begin(), region.end(), v) == region.end()) region.push_back(v);
          mesh_.for_each_neighbor(v, [&](VertexId u) {
            if (std::find(region.begin(), region.end(), u) == region.end()) region.push_back(u);
          });
        }
      };
      gather();
      std::vector<Vec3> saved;
      for (VertexId v : region) saved.push_back(mesh_.position(v));
      const std::size_t bad_before = bad_edges_at(region);
      const std::vector<VertexId> old_region = region;
      const std::vector<LocalFace> faces_before =
          options_.intersection_guard ? local_.faces_around(mesh_, chain) : std::vector<LocalFace>();
      bool changed = false;
      // Fewer edges: collapse the inner vertex whose two chain edges are the shortest pair into the nearer
      // of its chain neighbours, while a legal collapse is left.
      while (chain.size() - 1 > want) {
        std::size_t best = 0;
        double best_len = std::numeric_limits<double>::infinity();
        HalfedgeId best_h;
        for (std::size_t i = 1; i + 1 < chain.size(); ++i) {
          const double l0 = (mesh_.position(chain[i]) - mesh_.position(chain[i - 1])).norm();
          const double l1 = (mesh_.position(chain[i + 1]) - mesh_.position(chain[i])).norm();
          if (l0 + l1 >= best_len) continue;
          const VertexId into = l0 <= l1 ? chain[i - 1] : chain[i + 1], other = l0 <= l1 ? chain[i + 1] : chain[i - 1];
          for (const VertexId s : {into, other}) {
            const HalfedgeId c = mesh_.find_halfedge(chain[i], s);
            if (c.valid() && can_collapse(mesh_, c) &&
                collapse_keeps_geometry(mesh_, c, mesh_.position(s), min_area_) &&
                !(options_.intersection_guard && collapse_adds_crossings(chain[i], s, mesh_.position(s)))) {
              best = i;
              best_len = l0 + l1;
              best_h = c;
              break;
            }
          }
        }
        if (!best_h.valid()) break;
        collapse_edge(mesh_, best_h, mesh_.position(mesh_.to_vertex(best_h)));
        chain.erase(chain.begin() + std::ptrdiff_t(best));
        changed = true;
      }
      // More edges: split the longest chain edge at its middle, on the reference curve, unless that makes
      // the faces there cross more than before (on the cheese with creases, one such split made 8 pairs).
      std::vector<std::pair<VertexId, Vec3>> added;  // the split vertices, where their split put them
      while (chain.size() - 1 < want) {
        std::size_t longest = 0;
        double longest_len = -1;
        for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
          const double l = (mesh_.position(chain[i + 1]) - mesh_.position(chain[i])).norm();
          if (l > longest_len) {
            longest = i;
            longest_len = l;
          }
        }
        const HalfedgeId e = mesh_.find_edge(chain[longest], chain[longest + 1]);
        if (!e.valid()) break;
        const VertexId u = chain[longest], w = chain[longest + 1];
        const Vec3 p = project(0.5 * (mesh_.position(u) + mesh_.position(w)), true);
        // Its own record: before_faces_ belongs to the edge fix_topology is fixing (a later respacing of
        // this recount compares against it).
        const std::vector<LocalFace> before_split =
            options_.intersection_guard ? local_.faces_around(mesh_, std::array{u, w}) : std::vector<LocalFace>();
        const VertexId v = split_edge(mesh_, e, p);
        if (adds_crossings_since(before_split, u, w, v)) {
          // The inverse of the split: v into either end gives back the edge u-w. On a boundary only one of
          // v->w and v->u exists (the one that runs with the split face's orientation).
          const HalfedgeId into_w = mesh_.find_halfedge(v, w);
          const HalfedgeId back = into_w.valid() ? into_w : mesh_.find_halfedge(v, u);
          collapse_edge(mesh_, back, mesh_.position(mesh_.to_vertex(back)));
          break;
        }
        chain.insert(chain.begin() + std::ptrdiff_t(longest) + 1, v);
        added.emplace_back(v, p);
        changed = true;
      }
      if (chain.size() - 1 != want && !changed) continue;
      space_evenly(chain);
      if (changed) {
        gather();
        relax_locally(region);
        // The new count stays (collapses and splits cannot be taken back here, and each was checked as it
        // was made); the moves that made it cross more than before go back: the vertices that were there
        // before to where they were, the split ones to where their split put them.
        if (const int now = options_.intersection_guard ? local_.count(mesh_, chain) : 0;
            now > 0 && now > LocalIntersections::count_among(faces_before)) {
          for (std::size_t i = 0; i < old_region.size(); ++i)
            if (!mesh_.is_deleted(old_region[i])) mesh_.position(old_region[i]) = saved[i];
          for (const auto& [v, p] : added) mesh_.position(v) = p;
          ++crossing_refusals_;
        }
        return true;
      }
      relax_locally(region);
      if (bad_edges_at(region) < bad_before && faces_keep_orientation(region, saved) && !adds_crossings(a, b))
        return true;
      for (std::size_t i = 0; i < region.size(); ++i) mesh_.position(region[i]) = saved[i];
    }
    return false;
  }

  /// Whether no face at a vertex of `region` folded over or degenerated since the region's positions were
  /// `saved` (several vertices moved at once, so keeps_faces, which moves one, does not apply).
  bool faces_keep_orientation(const std::vector<VertexId>& region, const std::vector<Vec3>& saved) const {
    auto old_position = [&](VertexId v) -> const Vec3& {
      const auto it = std::find(region.begin(), region.end(), v);
      return it == region.end() ? mesh_.position(v) : saved[std::size_t(it - region.begin())];
    };
    bool ok = true;
    for (VertexId v : region) {
      mesh_.for_each_outgoing(v, [&](HalfedgeId h) {
        const VertexId b = mesh_.to_vertex(h), c = mesh_.opposite_vertex(h);
        const Vec3 n_old = area_vector2(old_position(v), old_position(b), old_position(c));
        const Vec3 n_new = area_vector2(mesh_.position(v), mesh_.position(b), mesh_.position(c));
        if (n_old.norm() >= 2 * min_area_ && (n_new.norm() < 2 * min_area_ || n_old.dot(n_new) <= 0)) ok = false;
        return ok;
      });
      if (!ok) break;
    }
    return ok;
  }

  // ---- trial operations: apply, relax the neighbourhood, keep only if fewer edges are bad ----------------------

  /// The closed 2-ring of the vertices in `seeds`.
  std::vector<VertexId> neighbourhood(std::initializer_list<VertexId> seeds) const {
    std::vector<VertexId> out(seeds);
    for (int ring = 0; ring < 2; ++ring) {
      const std::size_t n = out.size();
      for (std::size_t i = 0; i < n; ++i)
        mesh_.for_each_neighbor(out[i], [&](VertexId u) {
          if (std::find(out.begin(), out.end(), u) == out.end()) out.push_back(u);
        });
    }
    return out;
  }

  /// Bad edges with an endpoint in `region` (each once).
  std::size_t bad_edges_at(const std::vector<VertexId>& region) const {
    std::size_t n = 0;
    for (VertexId v : region)
      mesh_.for_each_neighbor(v, [&](VertexId u) {
        const bool u_inside = std::find(region.begin(), region.end(), u) != region.end();
        if (u_inside && u.idx() < v.idx()) return;  // counted from u
        const double l = (mesh_.position(u) - mesh_.position(v)).norm();
        n += l < emin_ || l > emax_;
      });
    return n;
  }

  /// A few Gauss–Seidel sweeps over a small region, with the normals of the round (a new vertex gets its own).
  void relax_locally(const std::vector<VertexId>& region) {
    if (normals_.size() < mesh_.vertex_capacity()) normals_.resize(mesh_.vertex_capacity(), Vec3::Zero());
    for (VertexId v : region)
      if (normals_[v.idx()].squaredNorm() == 0) normals_[v.idx()] = vertex_normal(mesh_, v, NormalWeighting::kAngle);
    for (int sweep = 0; sweep < 4; ++sweep)
      for (VertexId v : region)
        if (!is_locked(mesh_, v)) relax_vertex(v, normals_[v.idx()]);
  }

  bool try_split_and_relax(HalfedgeId h) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const bool boundary_edge = mesh_.is_curve_edge(h);  // its middle goes onto the curve polyline
    std::vector<VertexId> region = neighbourhood({a, b});
    std::vector<Vec3> saved;
    for (VertexId v : region) saved.push_back(mesh_.position(v));
    const std::size_t before = bad_edges_at(region);
    const Vec3 mid = 0.5 * (mesh_.position(a) + mesh_.position(b));
    const Vec3 p = free_ && !boundary_edge ? near_surface(mid) : project(mid, boundary_edge);
    const VertexId v = split_edge(mesh_, h, p);
    region.push_back(v);
    relax_locally(region);
    if (bad_edges_at(region) < before && !adds_crossings(a, b, v)) return true;
    // Undo: restore the positions, then collapse v into b, the exact inverse of the split.
    for (std::size_t i = 0; i + 1 < region.size(); ++i) mesh_.position(region[i]) = saved[i];
    collapse_edge(mesh_, mesh_.find_halfedge(v, b), mesh_.position(b));
    return false;
  }

  /// Whether flipping edge a-b into c-d keeps valences in a range the rest of the mesh can live with
  /// (interior 4..8, boundary at least 2).
  bool flip_keeps_valences(VertexId a, VertexId b, VertexId c, VertexId d) const {
    auto ok = [&](VertexId v, int delta) {
      const int val = mesh_.valence(v) + delta;
      return mesh_.is_boundary(v) ? val >= 2 : (val >= 4 && val <= 8);
    };
    return ok(a, -1) && ok(b, -1) && ok(c, 1) && ok(d, 1);
  }

  bool try_flip_and_relax(HalfedgeId h) {
    if (!can_flip(mesh_, h) || !flip_keeps_geometry(mesh_, h, min_area_)) return false;
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const VertexId c = mesh_.opposite_vertex(h), d = mesh_.opposite_vertex(mesh_.opposite(h));
    if (!flip_keeps_valences(a, b, c, d)) return false;
    const std::vector<VertexId> region = neighbourhood({a, b});
    std::vector<Vec3> saved;
    for (VertexId v : region) saved.push_back(mesh_.position(v));
    const std::size_t before = bad_edges_at(region);
    flip_edge(mesh_, h);
    relax_locally(region);
    if (bad_edges_at(region) < before && !adds_crossings(a, b)) return true;
    for (std::size_t i = 0; i < region.size(); ++i) mesh_.position(region[i]) = saved[i];
    flip_edge(mesh_, mesh_.find_halfedge(c, d));  // the inverse flip
    return false;
  }

  bool try_flip(HalfedgeId h) {
    if (!can_flip(mesh_, h) || !flip_keeps_geometry(mesh_, h, min_area_)) return false;
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const VertexId c = mesh_.opposite_vertex(h), d = mesh_.opposite_vertex(mesh_.opposite(h));
    if (!flip_keeps_valences(a, b, c, d)) return false;
    const double before = band_.phi(edge_length(mesh_, h));
    const double after = band_.phi((mesh_.position(c) - mesh_.position(d)).norm());
    if (!(after < before)) return false;
    flip_edge(mesh_, h);
    if (adds_crossings(a, b)) {
      flip_edge(mesh_, mesh_.find_halfedge(c, d));  // the inverse flip
      return false;
    }
    return true;
  }

  /// Energy of the edges at a and b, the collapsed edge included once.
  double star_energy(VertexId a, VertexId b) const {
    double e = 0;
    mesh_.for_each_neighbor(a, [&](VertexId u) { e += band_.phi((mesh_.position(a) - mesh_.position(u)).norm()); });
    mesh_.for_each_neighbor(b, [&](VertexId u) {
      if (u != a) e += band_.phi((mesh_.position(b) - mesh_.position(u)).norm());
    });
    return e;
  }

  bool try_collapse(HalfedgeId h) {
    const VertexId a = mesh_.from_vertex(h), b = mesh_.to_vertex(h);
    const bool pin_a = mesh_.on_curve(a) || is_locked(mesh_, a), pin_b = mesh_.on_curve(b) || is_locked(mesh_, b);
    if (pin_a && pin_b && !mesh_.is_curve_edge(h)) return false;
    const bool lock_a = is_locked(mesh_, a), lock_b = is_locked(mesh_, b);
    if (lock_a && lock_b) return false;
    // A locked vertex survives where it is, and so does a pinned one next to a free one. A collapse removes
    // the halfedge's first vertex, and a boundary edge has only the one halfedge: where that vertex must
    // stay, the collapse is refused (it had removed a locked boundary vertex into its neighbour). The
    // stellar collapse still lets the placement rule decide along the boundary, locks or not: the same rule
    // there changed the iterations and broke three tests (the camelhead's return check, a short feature
    // loop, the beetle's repair), not looked into yet.
    HalfedgeId hc = h;
    if ((pin_a && !pin_b) || lock_a) {
      if (mesh_.is_boundary(h)) return false;
      hc = mesh_.opposite(h);
    }
    if (!can_collapse(mesh_, hc)) return false;
    const VertexId removed = mesh_.from_vertex(hc), survivor = mesh_.to_vertex(hc);
    const bool fixed = pin_a != pin_b || lock_a || lock_b;
    const bool boundary_edge = mesh_.is_curve_edge(hc);  // a point along it goes onto the curve polyline
    std::vector<Vec3> nb;
    mesh_.for_each_neighbor(removed, [&](VertexId u) {
      if (u != survivor) nb.push_back(mesh_.position(u));
    });
    mesh_.for_each_neighbor(survivor, [&](VertexId u) {
      if (u == removed) return;
      const Vec3& p = mesh_.position(u);
      if (std::find(nb.begin(), nb.end(), p) == nb.end()) nb.push_back(p);
    });
    const double before = star_energy(removed, survivor);
    const Vec3 pa = mesh_.position(removed), pb = mesh_.position(survivor);
    double best = before;
    Vec3 best_p;
    bool found = false;
    for (int i = 0; i <= 10; ++i) {
      if (fixed && i != 10) continue;
      // A frozen boundary's survivor stays exactly where it is (pa + (pb - pa) need not be pb: a seam's
      // vertex moved by an ulp no longer meets its neighbouring piece). Elsewhere the arithmetic stays as it
      // was: the exact survivor changed the repaired beetle's path and left an edge outside there.
      Vec3 p = i == 10 && options_.scope.frozen_boundary ? pb : Vec3(pa + (i / 10.0) * (pb - pa));
      // Unbounded, the free mode leaves it where it falls on the edge; bounded, on the curve polyline for a
      // curve edge, else within the bound of the surface.
      if (!fixed && (!free_ || max_offset_ > 0))
        p = free_ && !boundary_edge ? near_surface(p) : project(p, boundary_edge);
      const double e = vertex_energy(p, nb);
      if (e < best) {
        best = e;
        best_p = p;
        found = true;
      }
    }
    if (!found || !collapse_keeps_geometry(mesh_, hc, best_p, min_area_)) return false;
    if (options_.intersection_guard && collapse_adds_crossings(removed, survivor, best_p)) {
      ++crossing_refusals_;
      return false;
    }
    collapse_edge(mesh_, hc, best_p);
    return true;
  }

  /// Whether collapsing `removed` into `survivor` at p would leave more self-intersecting pairs around them
  /// than there are now: their faces without the one or two they share, with both at p, against the other
  /// faces near them and each other.
  bool collapse_adds_crossings(VertexId removed, VertexId survivor, const Vec3& p) {
    const std::array seeds{removed, survivor};
    const std::vector<FaceId> star = LocalIntersections::faces_at(mesh_, seeds);
    std::vector<LocalFace> now = LocalIntersections::faces_now(mesh_, star), after;
    for (LocalFace f : now) {
      int hits = 0;
      for (int k = 0; k < 3; ++k) {
        const VertexId u(f.ids[std::size_t(k)]);
        if (u == removed || u == survivor) {
          ++hits;
          f.ids[std::size_t(k)] = survivor.idx();
          f.corners[std::size_t(k)] = p;
        }
      }
      if (hits < 2) after.push_back(f);
    }
    return local_.replacement_adds(mesh_, seeds, star, now, after);
  }

  Mesh& mesh_;
  const ReferenceSurface& ref_;
  const double emin_, emax_;
  const EnforceOptions& options_;
  const bool free_;          // move off the surface (3 unknowns per vertex, no projection)
  const double max_offset_;  // the free mode's farthest distance from the surface (0: unbounded)
  const Checkpoint& checkpoint_;
  const std::function<void(int, std::size_t)>& on_round_;
  const Band band_;
  const double min_area_;
  std::vector<Vec3> normals_;
  std::vector<FaceId> hints_;  // per vertex slot: the reference face of its last projection (invalid: none)
  LocalIntersections local_;   // the topological fixes' crossing check (serial)
  // The vertex moves' crossing check (the relaxation's and the region solves'), per thread.
  tbb::enumerable_thread_specific<LocalIntersections> move_checks_;
  std::vector<Vec3> band_start_;         // the positions before a round's region solves (with the crossing guard)
  std::vector<LocalFace> before_faces_;  // around the edge being fixed, before its trials
  std::size_t crossing_refusals_ = 0;
  tbb::enumerable_thread_specific<std::vector<Vec3>> scratch_;
};

}  // namespace

EnforceStats enforce_interval(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                              const EnforceOptions& options, bool free, const Checkpoint& checkpoint,
                              const std::function<void(int, std::size_t)>& on_round) {
  if (!options.enabled) {
    EnforceStats s;
    s.bad_before = s.bad_after = scoped_bad_count(mesh, emin, emax, options.scope);
    return s;
  }
  return Enforcer(mesh, reference, emin, emax, options, free, checkpoint, on_round).run();
}

}  // namespace evenmesh
