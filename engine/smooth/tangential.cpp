// The k-ring tangential low-pass filter (the paper's Algorithm 2).
#include "engine/smooth/tangential.h"

#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/mesh/topology.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace evenmesh {

namespace {

/// The weighted ring sum of v for k = 2 (ring 1 weight 1, ring 2 weight 1/2), bit-identical to summing
/// NeighborhoodCollector::k_ring(adjacency, v, 2) in its BFS order: ring 1 is v's row (rows hold each
/// neighbour once), ring 2 is every first-seen neighbour of the ring-1 vertices in row order. Summed while
/// discovered, so the ring is never stored and read back: the filter's hottest loop (k = 2 is the default).
/// `seen` is a mark per vertex slot (reserved for the mesh), not a hash set: an insert is a load and a store.
void two_ring_sum(const Mesh& mesh, const VertexAdjacency& adjacency, VertexId v, MarkedVertexSet& seen, Vec3& acc,
                  double& weight_sum) {
  seen.clear();
  seen.insert(v);
  const auto ring1 = adjacency.neighbors(v);
  for (VertexId u : ring1) {
    seen.insert(u);
    acc += 1.0 * mesh.position(u);
    weight_sum += 1.0;
  }
  for (VertexId u : ring1)
    for (VertexId w : adjacency.neighbors(u))
      if (seen.insert(w)) {
        acc += 0.5 * mesh.position(w);
        weight_sum += 0.5;
      }
}

/// A feature vertex's step in 1-D: towards the middle, by arc length, of the path from one of its two
/// feature neighbours through v to the other, and along that path (zero unless it has exactly two: a
/// corner, or the end of a curve, stays). Along the path, not along the chord between the neighbours: where
/// the curve turns sharply at v (a turn left unlocked, FeatureOptions::min_corner_spacing), the chord points
/// off the curve, and a step along it took v out of the projection's reach of the input's polyline, where
/// it stayed for good (on a straight curve the two steps are the same).
Vec3 along_curve(const Mesh& mesh, VertexId v) {
  VertexId ends[2];
  if (feature_neighbors(mesh, v, ends) != 2) return Vec3::Zero();
  const Vec3& p = mesh.position(v);
  const Vec3 to0 = mesh.position(ends[0]) - p, to1 = mesh.position(ends[1]) - p;
  const double s0 = to0.norm(), s1 = to1.norm();
  if (!(s0 > 0) || !(s1 > 0)) return Vec3::Zero();
  // The middle lies at arc length (s0 + s1) / 2 from either end: |s1 - s0| / 2 from v, towards the farther.
  const double step = 0.5 * (s1 - s0);
  return step > 0 ? (step / s1) * to1 : (-step / s0) * to0;
}

/// Whether a neighbour of v lies on a feature curve.
bool next_to_locked_boundary(const Mesh& mesh, const VertexAdjacency& adjacency, VertexId v) {
  for (VertexId u : adjacency.neighbors(v))
    if ((mesh.vertex_flags(u) & kVertexLocked) && mesh.is_boundary(u)) return true;
  return false;
}

bool next_to_feature(const Mesh& mesh, const VertexAdjacency& adjacency, VertexId v) {
  for (VertexId u : adjacency.neighbors(v))
    if (mesh.vertex_flags(u) & kVertexFeature) return true;
  return false;
}

/// The factor of v's step under fold damping (SmoothingOptions::fold_damping_start/end). v sits in a fold
/// when two of its 1-ring neighbours rise steeply out of its tangent plane (unit normal n) on opposite sides
/// of v: the floor of a slit, the rim of a thin ear. Next to a crease, the steep neighbours are all on the
/// crease's side, so such a vertex is not damped; on a crease that turns by θ they rise by about θ/2 on both
/// sides, so a start angle above θ/2 leaves that crease alone. The fold's steepness is the smaller elevation
/// of the steepest such pair (their tangential directions more than 90° apart); sin_start/sin_end are the
/// sines of the angles where the factor starts to fall and reaches 0. The first 16 steep neighbours are
/// weighed (a star with more is rare, and those already decide whether it folds).
double fold_damping(const Mesh& mesh, const VertexAdjacency& adjacency, VertexId v, const Vec3& n, double sin_start,
                    double sin_end) {
  constexpr int kMaxSteep = 16;
  Vec3 lateral[kMaxSteep];
  double rise[kMaxSteep];
  int steep = 0;
  const Vec3& p = mesh.position(v);
  const double sin_start2 = sin_start * sin_start;
  for (VertexId u : adjacency.neighbors(v)) {
    const Vec3 e = mesh.position(u) - p;
    const double len2 = e.squaredNorm(), up = e.dot(n);
    // Most neighbours are not steep: they are ruled out without a square root.
    if (!(len2 > 0) || up * up <= sin_start2 * len2 || steep == kMaxSteep) continue;
    lateral[steep] = e - up * n;
    rise[steep++] = std::abs(up) / std::sqrt(len2);
  }
  double fold = 0;
  for (int i = 0; i < steep; ++i)
    for (int j = i + 1; j < steep; ++j)
      if (lateral[i].dot(lateral[j]) < 0) fold = std::max(fold, std::min(rise[i], rise[j]));
  if (fold <= sin_start) return 1.0;
  if (fold >= sin_end) return 0.0;
  return (sin_end - fold) / (sin_end - sin_start);
}

}  // namespace

void tangential_smoothing(Mesh& mesh, int rings, const SmoothingOptions& options, SmoothingScratch& scratch) {
  const std::uint32_t nv = mesh.vertex_capacity();
  tbb::enumerable_thread_specific<NeighborhoodCollector> collectors;
  tbb::enumerable_thread_specific<MarkedVertexSet> seen_sets;
  std::vector<double> ring_weight(std::size_t(rings) + 1, 0.0);
  for (int r = 1; r <= rings; ++r) ring_weight[std::size_t(r)] = 1.0 / r;
  if (options.sweeps > 0) scratch.adjacency.build(mesh);  // the topology is fixed during the filter
  // Whether any vertex lies on a feature: without one, the per-vertex scan of the ring for a feature
  // neighbour is skipped (the filter is the hottest loop of an iteration).
  bool features = false;
  for (std::uint32_t v = 0; v < nv && !features; ++v)
    features = (mesh.vertex_flags(VertexId(v)) & kVertexFeature) && !mesh.is_deleted(VertexId(v));
  const bool damping = options.fold_damping_start < 90;
  const double sin_start = std::sin(options.fold_damping_start * std::numbers::pi / 180);
  const double sin_end = std::sin(std::min(options.fold_damping_end, 90.0) * std::numbers::pi / 180);
  for (int sweep = 0; sweep < options.sweeps; ++sweep) {
    compute_vertex_normals(mesh, options.normals, scratch.normals);
    scratch.next_positions.resize(nv);
    parallel_for_chunks(
        std::uint32_t(0), nv,
        [&](std::uint32_t begin, std::uint32_t end) {
          NeighborhoodCollector& collector = collectors.local();  // once per chunk: the lookup is not free
          MarkedVertexSet& seen = seen_sets.local();
          if (rings == 2) seen.reserve(nv);
          for (std::uint32_t vi = begin; vi < end; ++vi) {
            const VertexId v(vi);
            const Vec3& p = mesh.position(v);
            scratch.next_positions[vi] = p;
            if (mesh.is_deleted(v) || mesh.is_isolated(v) || mesh.is_boundary(v) ||
                (mesh.vertex_flags(v) & kVertexLocked))
              continue;
            if (mesh.vertex_flags(v) & kVertexFeature) {
              scratch.next_positions[vi] = p + options.lambda * along_curve(mesh, v);
              continue;
            }
            Vec3 acc = Vec3::Zero();
            double weight_sum = 0;
            if ((features && next_to_feature(mesh, scratch.adjacency, v)) ||
                (options.one_ring_next_to_locked_boundary && next_to_locked_boundary(mesh, scratch.adjacency, v))) {
              // Its wider rings reach across the crease, where the other side's vertices, seen from this side's
              // tangent plane, all lie near the crease and pull v onto it: the 1-ring alone, which the crease
              // vertices close, is balanced.
              for (VertexId u : scratch.adjacency.neighbors(v)) acc += mesh.position(u);
              weight_sum = double(scratch.adjacency.neighbors(v).size());
            } else if (rings == 2) {
              two_ring_sum(mesh, scratch.adjacency, v, seen, acc, weight_sum);
            } else {
              for (const auto& e : collector.k_ring(scratch.adjacency, v, rings)) {
                const double w = ring_weight[std::size_t(e.ring)];
                acc += w * mesh.position(e.vertex);
                weight_sum += w;
              }
            }
            if (weight_sum == 0) continue;
            Vec3 d = acc / weight_sum - p;
            const Vec3& n = scratch.normals[vi];
            d -= d.dot(n) * n;
            const double step = damping
                                    ? options.lambda * fold_damping(mesh, scratch.adjacency, v, n, sin_start, sin_end)
                                    : options.lambda;
            scratch.next_positions[vi] = p + step * d;
          }
        },
        512);
    std::copy(scratch.next_positions.begin(), scratch.next_positions.end(), mesh.positions().begin());
  }
}

}  // namespace evenmesh
