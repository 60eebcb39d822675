#include "engine/remesh/features.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/triangle.h"
#include "engine/mesh/topology.h"
#include "engine/stats/edge_stats.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>

namespace evenmesh {
namespace {

Vec3 face_normal(const Mesh& mesh, FaceId f) {
  return triangle_normal(mesh.position(mesh.face_vertex(f, 0)), mesh.position(mesh.face_vertex(f, 1)),
                         mesh.position(mesh.face_vertex(f, 2)));
}

bool is_feature(const Mesh& mesh, HalfedgeId h) { return (mesh.halfedge_flags(h) & kEdgeFeature) != 0; }

/// The connected pieces of a set of edges (representative halfedges): for each edge, in order, the smallest
/// vertex id of its piece (union-find over the vertices).
std::vector<std::uint32_t> piece_of_each_edge(const Mesh& mesh, const std::vector<std::uint32_t>& edges) {
  std::vector<std::uint32_t> parent(mesh.vertex_capacity());
  for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
  const auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (std::uint32_t hi : edges) {
    const HalfedgeId h(hi);
    const std::uint32_t a = find(mesh.from_vertex(h).idx()), b = find(mesh.to_vertex(h).idx());
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::uint32_t> piece(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) piece[i] = find(mesh.from_vertex(HalfedgeId(edges[i])).idx());
  return piece;
}

/// Unmarks the closed feature curves shorter than min_length: connected pieces of feature edges whose every
/// vertex has exactly two of them and lies off the boundary.
void unmark_short_loops(Mesh& mesh, double min_length, FeatureMarks& marks) {
  std::vector<std::uint32_t> edges;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!mesh.is_deleted(h) && mesh.is_edge_representative(h) && is_feature(mesh, h)) edges.push_back(hi);
  }
  if (edges.empty()) return;
  std::vector<std::uint8_t> degree(mesh.vertex_capacity(), 0);
  for (std::uint32_t hi : edges) {
    const HalfedgeId h(hi);
    for (const VertexId v : {mesh.from_vertex(h), mesh.to_vertex(h)})
      degree[v.idx()] = std::uint8_t(std::min(degree[v.idx()] + 1, 3));
  }
  const std::vector<std::uint32_t> piece = piece_of_each_edge(mesh, edges);
  std::vector<double> length(mesh.vertex_capacity(), 0.0);
  std::vector<std::uint8_t> open(mesh.vertex_capacity(), 0);  // the piece has a vertex that is not a loop's
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const HalfedgeId h(edges[i]);
    length[piece[i]] += edge_length(mesh, h);
    for (const VertexId v : {mesh.from_vertex(h), mesh.to_vertex(h)})
      if (degree[v.idx()] != 2 || mesh.is_boundary(v)) open[piece[i]] = 1;
  }
  std::vector<std::uint8_t> counted(mesh.vertex_capacity(), 0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::uint32_t root = piece[i];
    if (open[root] || length[root] >= min_length) continue;
    const HalfedgeId h(edges[i]);
    mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) & ~kEdgeFeature));
    ++marks.short_loop_edges;
    if (!counted[root]) {
      counted[root] = 1;
      ++marks.short_loops;
    }
  }
}

/// Joins each crease that ends one edge short of another feature vertex (FeatureOptions::join_angle): at an
/// end (a vertex off the boundary with one feature edge), of its other edges that lead to a vertex with a
/// feature or boundary edge, no longer than `max_length` and folding by more than `min_angle_deg`, the
/// sharpest (then the shortest) is marked. The end's own curve, up to two feature edges from it, does not
/// count (that would close a loop of three edges). Ends in ascending order; an end that a join already
/// reached is not one any more. Returns how many were joined.
std::size_t join_dangling_ends(Mesh& mesh, double min_angle_deg, double max_length) {
  VertexId ends_of[2];
  const auto feature_count = [&](VertexId v) { return feature_neighbors(mesh, v, ends_of); };
  const auto on_curve = [&](VertexId u) { return mesh.is_boundary(u) || feature_count(u) > 0; };
  std::vector<VertexId> ends;
  for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi) {
    const VertexId v(vi);
    if (!mesh.is_deleted(v) && !mesh.is_isolated(v) && !mesh.is_boundary(v) && feature_count(v) == 1) ends.push_back(v);
  }
  std::size_t joined = 0;
  std::vector<VertexId> own;  // the end's curve: its feature neighbour and that one's
  for (const VertexId v : ends) {
    if (feature_count(v) != 1) continue;
    own.clear();
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      if (!is_feature(mesh, h)) return;
      own.push_back(mesh.to_vertex(h));
      mesh.for_each_outgoing(mesh.to_vertex(h), [&](HalfedgeId g) {
        if (is_feature(mesh, g)) own.push_back(mesh.to_vertex(g));
      });
    });
    // v is off the boundary, so none of its edges is a boundary edge.
    HalfedgeId best;
    double best_angle = min_angle_deg, best_length = max_length;
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      if (is_feature(mesh, h)) return;
      const VertexId u = mesh.to_vertex(h);
      const double length = edge_length(mesh, h);
      if (length > max_length || std::find(own.begin(), own.end(), u) != own.end() || !on_curve(u)) return;
      const double angle = dihedral_angle_deg(mesh, h);
      if (angle > best_angle || (angle == best_angle && best.valid() && length < best_length)) {
        best = h;
        best_angle = angle;
        best_length = length;
      }
    });
    if (!best.valid()) continue;
    mesh.set_edge_flags(best, std::uint8_t(mesh.halfedge_flags(best) | kEdgeFeature));
    ++joined;
  }
  return joined;
}

/// Opens the narrow wedges (FeatureOptions::min_wedge_angle): at each vertex (ascending), of two feature
/// edges closer in direction than min_angle_deg, the one with the smaller dihedral angle is unmarked, and so
/// is its curve onwards until `clearance` of it is gone or the curve branches or ends. Edges in `given`
/// (marked by the caller) are never unmarked.
void open_narrow_wedges(Mesh& mesh, double min_angle_deg, double clearance, const std::vector<std::uint8_t>& given,
                        FeatureMarks& marks) {
  const double cos_min = std::cos(min_angle_deg * std::numbers::pi / 180);
  const auto direction = [&](HalfedgeId h) {
    const Vec3 d = mesh.position(mesh.to_vertex(h)) - mesh.position(mesh.from_vertex(h));
    const double n = d.norm();
    return n > 0 ? Vec3(d / n) : Vec3(Vec3::Zero());
  };
  std::vector<HalfedgeId> out;
  for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi) {
    const VertexId v(vi);
    if (mesh.is_deleted(v) || mesh.is_isolated(v)) continue;
    out.clear();
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      if (is_feature(mesh, h)) out.push_back(h);
    });
    if (out.size() < 2) continue;
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t j = i + 1; j < out.size(); ++j) {
        if (!is_feature(mesh, out[i]) || !is_feature(mesh, out[j])) continue;
        if (direction(out[i]).dot(direction(out[j])) <= cos_min) continue;
        HalfedgeId h = dihedral_angle_deg(mesh, out[i]) < dihedral_angle_deg(mesh, out[j]) ? out[i] : out[j];
        if (given[h.idx()]) h = h == out[i] ? out[j] : out[i];
        if (given[h.idx()]) continue;
        ++marks.opened_wedges;
        double walked = 0;
        while (h.valid() && walked < clearance && is_feature(mesh, h) && !given[h.idx()]) {
          mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) & ~kEdgeFeature));
          ++marks.wedge_edges;
          walked += edge_length(mesh, h);
          // On along the curve: the next vertex's one remaining feature edge, if it has exactly one.
          const VertexId next = mesh.to_vertex(h);
          HalfedgeId onward;
          int count = 0;
          mesh.for_each_outgoing(next, [&](HalfedgeId g) {
            if (is_feature(mesh, g)) {
              onward = g;
              ++count;
            }
          });
          h = count == 1 ? onward : HalfedgeId();
        }
      }
  }
}

/// The flank angle of sharp edge h: the largest dihedral angle among the other edges of its two faces that
/// are interior, not feature edges and not sharper than `angle` (0 when there is none). The sharp ones are
/// of h's own piece (they share a vertex with it): on a coarse CAD mesh (the 12-triangle cube) every face
/// has two crease edges, and counting them would make every crease rough.
double flank_angle(const Mesh& mesh, HalfedgeId h, double angle) {
  double flank = 0;
  for (const HalfedgeId side : {h, mesh.opposite(h)})
    for (const HalfedgeId e : {Mesh::next(side), Mesh::prev(side)}) {
      if (mesh.is_boundary(e) || is_feature(mesh, e)) continue;
      const double d = dihedral_angle_deg(mesh, e);
      if (d <= angle) flank = std::max(flank, d);
    }
  return flank;
}

/// Per piece id (a vertex slot, as piece_of_each_edge gives them): 1 where the median flank angle of the
/// piece's edges is above options.max_flank_angle. A crease of a machined part runs between smooth patches,
/// its flanks nearly flat (fandisk's median 1.4 degrees, the cheese's at most 15); a fold of a few noisy
/// facets on a scan sits among other folds (the bunny's pieces 30 to 45 degrees). The median, so that a
/// crease crossing a rough spot or meeting another crease at a junction is not dropped for it.
std::vector<std::uint8_t> rough_pieces(const Mesh& mesh, const std::vector<std::uint32_t>& sharp,
                                       const std::vector<std::uint32_t>& piece, const FeatureOptions& options) {
  std::vector<std::uint8_t> rough(mesh.vertex_capacity(), 0);
  if (!(options.max_flank_angle < 180) || sharp.empty()) return rough;
  std::vector<std::pair<std::uint32_t, double>> flanks(sharp.size());
  parallel_for(std::size_t(0), sharp.size(), [&](std::size_t i) {
    flanks[i] = {piece[i], flank_angle(mesh, HalfedgeId(sharp[i]), options.angle)};
  });
  std::sort(flanks.begin(), flanks.end());
  for (std::size_t begin = 0; begin < flanks.size();) {
    std::size_t end = begin;
    while (end < flanks.size() && flanks[end].first == flanks[begin].first) ++end;
    const std::size_t n = end - begin;
    // The lower median of an even count: a piece of two edges, one with flat flanks, is kept.
    const double median = flanks[begin + (n - 1) / 2].second;
    rough[flanks[begin].first] = median > options.max_flank_angle;
    begin = end;
  }
  return rough;
}

}  // namespace

std::vector<VertexId> find_cone_tips(const Mesh& mesh, double radius, double min_deficit_deg, double spacing,
                                     const std::vector<Vec3>& taken, double crease_angle, double crease_length) {
  if (!(min_deficit_deg > 0) || !(radius > 0)) return {};
  const std::uint32_t n = mesh.vertex_capacity();
  // The vertices on a crease piece (edges sharper than crease_angle) at least crease_length long.
  std::vector<std::uint8_t> on_crease(n, 0);
  {
    const std::vector<std::uint32_t> sharp =
        parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t hi) {
          const HalfedgeId h(hi);
          return !mesh.is_deleted(h) && mesh.is_edge_representative(h) && !mesh.is_boundary(h) &&
                 dihedral_angle_deg(mesh, h) > crease_angle;
        });
    const std::vector<std::uint32_t> piece = piece_of_each_edge(mesh, sharp);
    std::vector<double> length(n, 0.0);
    for (std::size_t i = 0; i < sharp.size(); ++i) length[piece[i]] += edge_length(mesh, HalfedgeId(sharp[i]));
    for (std::size_t i = 0; i < sharp.size(); ++i)
      if (length[piece[i]] >= crease_length) {
        const HalfedgeId h(sharp[i]);
        on_crease[mesh.from_vertex(h).idx()] = on_crease[mesh.to_vertex(h).idx()] = 1;
      }
  }
  const auto live = [&](VertexId v) { return !mesh.is_deleted(v) && !mesh.is_isolated(v); };
  // The angle deficit of each interior vertex.
  std::vector<double> deficit(n, 0.0);
  parallel_for(std::uint32_t(0), n, [&](std::uint32_t vi) {
    const VertexId v(vi);
    if (!live(v) || mesh.is_boundary(v)) return;
    double sum = 0;
    mesh.for_each_outgoing(v, [&](HalfedgeId h) {
      const VertexId b = mesh.to_vertex(h), c = mesh.opposite_vertex(h);
      sum += corner_angle(mesh.position(v), mesh.position(b), mesh.position(c));
    });
    deficit[vi] = 2 * std::numbers::pi - sum;
  });
  // The total deficit in each candidate's ball (a walk along edges, so that another sheet does not count).
  const double limit = min_deficit_deg * std::numbers::pi / 180;
  // Candidates: a deficit of their own of at least an eighth of the limit (a smooth surface's vertices have
  // little each, and a ball around every one of them was most of the cost on a fine input).
  const double own = limit / 8;
  const std::vector<std::uint32_t> candidates = parallel_filter(std::uint32_t(0), n, [&](std::uint32_t vi) {
    return deficit[vi] >= own && !on_crease[vi] && live(VertexId(vi)) && !mesh.is_boundary(VertexId(vi));
  });
  std::vector<double> total(candidates.size(), 0.0);
  parallel_for(std::size_t(0), candidates.size(), [&](std::size_t i) {
    const VertexId v(candidates[i]);
    const Vec3 center = mesh.position(v);
    std::vector<VertexId> ball{v};
    bool boundary = false;
    // The ball stops growing at kMaxBall vertices: one that holds more lies on a part of the input much
    // finer than the interval, and its total is what it holds by then.
    constexpr std::size_t kMaxBall = 256;
    for (std::size_t k = 0; k < ball.size() && !boundary && ball.size() < kMaxBall; ++k)
      mesh.for_each_neighbor(ball[k], [&](VertexId u) {
        if ((mesh.position(u) - center).norm() > radius || std::find(ball.begin(), ball.end(), u) != ball.end()) return;
        ball.push_back(u);
        boundary = boundary || mesh.is_boundary(u);
      });
    if (boundary) return;
    double sum = 0;
    for (VertexId u : ball) sum += deficit[u.idx()];
    total[i] = sum;
  });
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (total[i] > limit) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return total[a] != total[b] ? total[a] > total[b] : candidates[a] < candidates[b];
  });
  std::vector<VertexId> tips;
  std::vector<Vec3> kept = taken;
  for (std::size_t i : order) {
    const Vec3& p = mesh.position(VertexId(candidates[i]));
    if (std::any_of(kept.begin(), kept.end(), [&](const Vec3& q) { return (q - p).norm() < spacing; })) continue;
    tips.push_back(VertexId(candidates[i]));
    kept.push_back(p);
  }
  std::sort(tips.begin(), tips.end());
  return tips;
}

Vec3 feature_tangent(const Mesh& mesh, VertexId v) {
  VertexId ends[2];
  if (feature_neighbors(mesh, v, ends) != 2) return Vec3::Zero();
  const Vec3 d = mesh.position(ends[1]) - mesh.position(ends[0]);
  const double len = d.norm();
  return len > 0 ? Vec3(d / len) : Vec3::Zero();
}

double dihedral_angle_deg(const Mesh& mesh, HalfedgeId h) {
  const HalfedgeId o = mesh.opposite(h);
  if (!o.valid()) return 0;
  const Vec3 n0 = face_normal(mesh, Mesh::face(h)), n1 = face_normal(mesh, Mesh::face(o));
  if (n0.squaredNorm() == 0 || n1.squaredNorm() == 0) return 0;
  return std::acos(std::clamp(n0.dot(n1), -1.0, 1.0)) * 180 / std::numbers::pi;
}

std::array<std::size_t, 2> apply_user_features(Mesh& mesh, const FeatureOptions& options) {
  const auto live = [&](VertexId v, const char* what) {
    if (!v.valid() || v.idx() >= mesh.vertex_capacity() || mesh.is_deleted(v) || mesh.is_isolated(v))
      throw InputError(std::string(what) + " vertex " + (v.valid() ? std::to_string(v.idx()) : "invalid") +
                       " is not a vertex of the input mesh (" + std::to_string(mesh.vertex_capacity()) + " vertices)");
  };
  std::array<std::size_t, 2> added{0, 0};
  for (const auto& [a, b] : options.edges) {
    live(a, "feature edge");
    live(b, "feature edge");
    const HalfedgeId h = mesh.find_edge(a, b);
    if (!h.valid())
      throw InputError("feature edge " + std::to_string(a.idx()) + " " + std::to_string(b.idx()) +
                       " is not an edge of the input mesh");
    if (!is_feature(mesh, h)) ++added[0];
    mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) | kEdgeFeature));
  }
  for (const VertexId v : options.corners) {
    live(v, "corner");
    if (!(mesh.vertex_flags(v) & kVertexLocked)) ++added[1];
    mesh.set_vertex_flags(v, std::uint8_t(mesh.vertex_flags(v) | kVertexLocked));
  }
  return added;
}

FeatureMarks mark_features(Mesh& mesh, const FeatureOptions& options) {
  FeatureMarks marks;
  std::vector<std::uint8_t> given;  // the caller's feature edges, never unmarked
  if (options.detect && options.min_wedge_angle > 0) {
    given.resize(mesh.halfedge_capacity());
    for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi)
      given[hi] = !mesh.is_deleted(HalfedgeId(hi)) && is_feature(mesh, HalfedgeId(hi));
  }
  if (options.detect) {
    // Decided in parallel, written serially through set_edge_flags (which writes both halfedges).
    const std::vector<std::uint32_t> sharp =
        parallel_filter(std::uint32_t(0), mesh.halfedge_capacity(), [&](std::uint32_t hi) {
          const HalfedgeId h(hi);
          return !mesh.is_deleted(h) && mesh.is_edge_representative(h) && !mesh.is_boundary(h) &&
                 !is_feature(mesh, h) && dihedral_angle_deg(mesh, h) > options.angle;
        });
    // Pieces: the connected components of the sharp edges, with their length.
    const std::vector<std::uint32_t> piece = piece_of_each_edge(mesh, sharp);
    std::vector<double> piece_length(mesh.vertex_capacity(), 0.0);
    for (std::size_t i = 0; i < sharp.size(); ++i) piece_length[piece[i]] += edge_length(mesh, HalfedgeId(sharp[i]));
    // Corners inside each piece: its junctions and sharp turns (not its ends), as the corner rule below
    // will see them. A piece with more of them than its length holds at min_corner_spacing apart is a
    // scan's zigzag of noisy facets, not a crease: most of its corners would be merged, and the curve
    // between them is not the surface's (a scan's output was farther from the input where such a piece was
    // kept: bench/README.md, "Features").
    std::vector<std::uint8_t> degree(mesh.vertex_capacity(), 0);
    std::vector<std::array<std::uint32_t, 2>> ends(mesh.vertex_capacity());
    for (const std::uint32_t hi : sharp) {
      const HalfedgeId h(hi);
      const std::uint32_t a = mesh.from_vertex(h).idx(), b = mesh.to_vertex(h).idx();
      if (degree[a] < 2) ends[a][degree[a]] = b;
      if (degree[b] < 2) ends[b][degree[b]] = a;
      degree[a] = std::uint8_t(std::min(degree[a] + 1, 3));
      degree[b] = std::uint8_t(std::min(degree[b] + 1, 3));
    }
    std::vector<std::uint32_t> piece_corners(mesh.vertex_capacity(), 0);
    const double turn_limit = options.corner_angle * std::numbers::pi / 180;
    for (std::size_t i = 0; i < sharp.size(); ++i) {
      const HalfedgeId h(sharp[i]);
      for (const VertexId v : {mesh.from_vertex(h), mesh.to_vertex(h)}) {
        // Each vertex once: from the edge to its first sharp neighbour.
        const VertexId other = v == mesh.from_vertex(h) ? mesh.to_vertex(h) : mesh.from_vertex(h);
        if (ends[v.idx()][0] != other.idx()) continue;
        if (degree[v.idx()] == 1) continue;  // an end
        bool corner = degree[v.idx()] != 2 || mesh.is_boundary(v);
        if (!corner) {
          const Vec3 a = mesh.position(v) - mesh.position(VertexId(ends[v.idx()][0]));
          const Vec3 b = mesh.position(VertexId(ends[v.idx()][1])) - mesh.position(v);
          const double den = a.norm() * b.norm();
          corner = !(den > 0) || std::acos(std::clamp(a.dot(b) / den, -1.0, 1.0)) > turn_limit;
        }
        piece_corners[piece[i]] += corner;
      }
    }
    const std::vector<std::uint8_t> rough = rough_pieces(mesh, sharp, piece, options);
    for (std::size_t i = 0; i < sharp.size(); ++i) {
      const HalfedgeId h(sharp[i]);
      const bool zigzag = options.min_corner_spacing > 0 &&
                          double(piece_corners[piece[i]]) * options.min_corner_spacing > piece_length[piece[i]];
      if (piece_length[piece[i]] < options.min_curve_length || zigzag) {
        ++marks.dropped_edges;
        continue;
      }
      if (rough[piece[i]]) {
        ++marks.rough_edges;
        continue;
      }
      mesh.set_edge_flags(h, std::uint8_t(mesh.halfedge_flags(h) | kEdgeFeature));
      ++marks.detected_edges;
    }
  }
  const double join_angle = options.join_angle < 0 ? 0.5 * options.angle : options.join_angle;
  if (options.detect && join_angle > 0 && options.join_length > 0)
    marks.joined_ends = join_dangling_ends(mesh, join_angle, options.join_length);
  if (options.detect && options.min_wedge_angle > 0)
    open_narrow_wedges(mesh, options.min_wedge_angle, options.wedge_clearance, given, marks);
  if (options.min_loop_length > 0) unmark_short_loops(mesh, options.min_loop_length, marks);
  const double max_turn = options.corner_angle * std::numbers::pi / 180;
  // Candidates: junctions and ends of curves (not two feature edges, or on the boundary), which cannot slide
  // along a curve, come first; then the sharp turns of a curve, in vertex order within each kind.
  std::vector<std::pair<int, VertexId>> candidates;  // (0: junction or end, 1: sharp turn; vertex)
  for (std::uint32_t vi = 0; vi < mesh.vertex_capacity(); ++vi) {
    const VertexId v(vi);
    if (mesh.is_deleted(v) || mesh.is_isolated(v)) continue;
    const bool boundary = mesh.is_boundary(v);
    VertexId ends[2];
    const int features = feature_neighbors(mesh, v, ends);
    if (features == 0) continue;
    mesh.set_vertex_flags(v, std::uint8_t(mesh.vertex_flags(v) | kVertexFeature));
    if (features != 2 || boundary) {
      candidates.emplace_back(0, v);
      continue;
    }
    const Vec3 a = mesh.position(v) - mesh.position(ends[0]), b = mesh.position(ends[1]) - mesh.position(v);
    const double den = a.norm() * b.norm();
    if (!(den > 0) || std::acos(std::clamp(a.dot(b) / den, -1.0, 1.0)) > max_turn)
      candidates.emplace_back(1, v);
    else
      ++marks.curve_vertices;
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  // Of two candidates closer than min_corner_spacing only the first becomes a corner: a sharp turn next to
  // a junction is unlocked rather than the junction, since the turn can still slide along its curve. The
  // corners kept so far are looked up in a hash grid of that cell size.
  const double spacing = options.min_corner_spacing;
  std::unordered_map<std::uint64_t, std::vector<VertexId>> grid;
  const auto cell_of = [&](const Vec3& p, int dx, int dy, int dz) {
    const auto c = [&](double x, int d) { return std::uint64_t(std::int64_t(std::floor(x / spacing)) + d) & 0x1fffff; };
    return c(p.x(), dx) | c(p.y(), dy) << 21 | c(p.z(), dz) << 42;
  };
  for (const auto& [kind, v] : candidates) {
    const Vec3& p = mesh.position(v);
    bool crowded = false;
    if (spacing > 0)
      for (int dx = -1; dx <= 1 && !crowded; ++dx)
        for (int dy = -1; dy <= 1 && !crowded; ++dy)
          for (int dz = -1; dz <= 1 && !crowded; ++dz) {
            const auto it = grid.find(cell_of(p, dx, dy, dz));
            if (it == grid.end()) continue;
            for (const VertexId c : it->second)
              if ((mesh.position(c) - p).norm() < spacing) crowded = true;
          }
    if (crowded) {
      ++marks.merged_corners;
      continue;
    }
    marks.corners.push_back(v);
    if (spacing > 0) grid[cell_of(p, 0, 0, 0)].push_back(v);
  }
  std::sort(marks.corners.begin(), marks.corners.end());
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!mesh.is_deleted(h) && mesh.is_edge_representative(h) && is_feature(mesh, h)) ++marks.edges;
  }
  return marks;
}

}  // namespace evenmesh
