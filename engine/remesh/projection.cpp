#include "engine/remesh/projection.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"
#include "engine/geometry/triangle.h"
#include "engine/mesh/topology.h"
#include "engine/remesh/local_intersections.h"
#include "engine/schedule/cells.h"
#include "engine/stats/edge_stats.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

namespace evenmesh {
namespace {

/// The mesh's twins, shared; null with garbage (the walk needs primitive = face).
std::shared_ptr<const std::vector<std::uint32_t>> twins_of(const Mesh& mesh) {
  if (mesh.has_garbage()) return nullptr;
  return std::make_shared<const std::vector<std::uint32_t>>(mesh.opposites().begin(), mesh.opposites().end());
}

/// The boundary halfedges and the feature edges (once each: the smaller halfedge) of the soup as segments,
/// in halfedge order (the order curve_polyline(mesh) gives for the compacted mesh the soup, twins and flags
/// came from). `flags`: 3 per face, or empty for none.
SegmentBvh curve_polyline(const TriangleSoup& soup, const std::vector<std::uint32_t>& twins,
                          std::span<const std::uint8_t> flags) {
  std::vector<Segment> segments;
  for (std::uint32_t h = 0; h < twins.size(); ++h) {
    const bool feature = !flags.empty() && (flags[h] & kEdgeFeature) && twins[h] > h;
    if (twins[h] == kInvalidIndex || feature) {
      const Triangle& t = soup.triangles[h / 3];
      segments.push_back({t[h % 3], t[(h % 3 + 1) % 3]});
    }
  }
  return SegmentBvh(soup.positions, segments);
}

SegmentBvh curve_polyline(const Mesh& mesh) {
  std::vector<Segment> segments;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!mesh.is_deleted(h) && mesh.is_edge_representative(h) && mesh.is_curve_edge(h))
      segments.push_back({mesh.from_vertex(h).idx(), mesh.to_vertex(h).idx()});
  }
  return SegmentBvh(mesh.positions(), segments);
}

/// The nearer hit within max_distance of the rays from p along +n and -n, if any. The bound matters: an
/// unbounded ray that misses the near sheet would fetch a point on a far part of the surface.
std::optional<Vec3> nearest_normal_hit(const TriangleBvh& bvh, const Vec3& p, const Vec3& n, double max_distance) {
  const auto up = bvh.intersect(p, n, 0.0, max_distance);
  const auto down = bvh.intersect(p, -n, 0.0, max_distance);
  if (!up && !down) return std::nullopt;
  if (up && (!down || up->t <= down->t)) return p + up->t * n;
  return p - down->t * n;
}

/// Whether the face of `hit` faces the way of the vertex normal n (always true for a zero normal).
bool faces_along(const ReferenceSurface& reference, const ClosestHit& hit, const Vec3& n) {
  return n.squaredNorm() == 0 || n.dot(reference.face_normal(hit.face)) > 0;
}

}  // namespace

ReferenceSurface::ReferenceSurface(const Mesh& mesh)
    : triangles_(TriangleBvh::from_mesh(mesh)), boundary_(curve_polyline(mesh)) {
  // Twins for the neighbourhood walk, in the BVH's primitive order (= face order for a compacted mesh; the
  // walk is only offered then).
  twins_ = twins_of(mesh);
}

ReferenceSurface::ReferenceSurface(const Mesh& mesh, const MeshSnapshot& snapshot)
    : ReferenceSurface(snapshot, twins_of(mesh)) {}  // the twins' size checks the face count

namespace {
const std::shared_ptr<const TriangleSoup>& checked_soup(
    const MeshSnapshot& snapshot, const std::shared_ptr<const std::vector<std::uint32_t>>& twins) {
  EVENMESH_CHECK(!snapshot.empty() && twins && twins->size() == 3 * snapshot.num_faces(),
                 "a reference surface built on a snapshot needs that snapshot's twins (and a mesh without garbage)");
  return snapshot.soup();
}
}  // namespace

ReferenceSurface::ReferenceSurface(const MeshSnapshot& snapshot,
                                   std::shared_ptr<const std::vector<std::uint32_t>> twins)
    : triangles_(checked_soup(snapshot, twins)),
      boundary_(curve_polyline(*snapshot.soup(), *twins, snapshot.halfedge_flags())),
      twins_(std::move(twins)) {}

Vec3 ReferenceSurface::face_normal(FaceId f) const {
  const Triangle& t = triangles_.triangle_of(f);
  const std::span<const Vec3> pos = triangles_.positions();
  return triangle_normal(pos[t[0]], pos[t[1]], pos[t[2]]);
}

ClosestHit ReferenceSurface::closest_point_near(const Vec3& p, FaceId start, int max_steps) const {
  ClosestHit none{Vec3::Zero(), Vec3::Zero(), FaceId(), std::numeric_limits<double>::infinity()};
  const std::span<const Triangle> tris = triangles_.triangles();
  if (!twins_ || !start.valid() || start.idx() >= tris.size()) return none;
  const std::vector<std::uint32_t>& twins = *twins_;
  const std::span<const Vec3> pos = triangles_.positions();
  auto evaluate = [&](std::uint32_t f, ClosestHit& out) {
    const Triangle& t = tris[f];
    const TrianglePoint tp = closest_point_on_triangle(p, pos[t[0]], pos[t[1]], pos[t[2]]);
    out.point = tp.point;
    out.barycentric = tp.barycentric;
    out.face = FaceId(f);
    out.distance = (tp.point - p).norm();
  };
  ClosestHit best = none, trial = none;
  evaluate(start.idx(), best);
  for (int step = 0; step < max_steps; ++step) {
    const std::uint32_t f = best.face.idx();
    int zeros = 0, corner = -1;
    for (int i = 0; i < 3; ++i)
      if (best.barycentric[i] == 0)
        ++zeros;
      else
        corner = i;
    if (zeros == 0) return best;  // interior: a local minimum of the distance over the surface
    const FaceId before = best.face;
    auto consider = [&](std::uint32_t g) {
      evaluate(g, trial);
      if (trial.distance < best.distance || (trial.distance == best.distance && trial.face < best.face)) best = trial;
    };
    if (zeros == 1) {
      // On the edge opposite the corner whose weight is 0: the face across it.
      int zero = 0;
      while (best.barycentric[zero] != 0) ++zero;
      const std::uint32_t h = 3 * f + std::uint32_t((zero + 1) % 3);  // the halfedge that corner does not touch
      if (twins[h] != kInvalidIndex) consider(twins[h] / 3);
    } else {
      // At a vertex (the corner with weight 1): every face around it, both ways round on a boundary.
      const std::uint32_t h0 = 3 * f + std::uint32_t(corner);
      for (int dir = 0; dir < 2; ++dir) {
        std::uint32_t h = h0;
        for (int guard = 0; guard < 64; ++guard) {
          // ccw: opposite(prev(h)); cw: next(opposite(h)).
          const std::uint32_t o = dir == 0 ? twins[h - h % 3 + (h % 3 + 2) % 3] : twins[h];
          if (o == kInvalidIndex) break;
          h = dir == 0 ? o : o - o % 3 + (o % 3 + 1) % 3;
          if (h == h0) {
            dir = 2;  // a full turn: interior vertex, no need to go the other way
            break;
          }
          consider(h / 3);
        }
      }
    }
    if (best.face == before) return best;  // no neighbour is closer: a local minimum on an edge or vertex
  }
  return none;
}

ClosestHit ReferenceSurface::project(const Vec3& p, const Vec3& n, double max_distance, bool* fell_back) const {
  if (n.squaredNorm() > 0) {
    const ClosestHit hit = triangles_.closest_point_facing(p, n, 0.0, max_distance);
    if (hit.valid()) return hit;
  }
  if (fell_back) *fell_back = true;
  return triangles_.closest_point(p);
}

std::size_t ReferenceSurface::memory_bytes() const {
  const EmbreeMemory t = triangles_.embree_memory(), b = boundary_.embree_memory();
  return triangles_.memory_bytes() + boundary_.memory_bytes() +
         std::size_t(std::max<std::int64_t>(0, t.current_bytes)) +
         std::size_t(std::max<std::int64_t>(0, b.current_bytes)) +
         (twins_ ? twins_->capacity() * sizeof(std::uint32_t) : 0);
}

ProjectionStats project_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                     const ProjectionOptions& options, BoundaryMode boundary, double max_ray,
                                     std::vector<FaceId>* hints) {
  ProjectionStats stats;
  const std::uint32_t nv = mesh.vertex_capacity();
  // Partition the live vertices into interior and curve queries (ascending ids: deterministic). Curve
  // vertices (boundary, features) go onto the reference's curve polyline; with BoundaryMode::kFixed the
  // boundary stays where it is.
  const auto projected = [&](std::uint32_t v, bool curve_vertex) {
    const VertexId vv(v);
    return !mesh.is_deleted(vv) && !mesh.is_isolated(vv) && !(mesh.vertex_flags(vv) & kVertexLocked) &&
           mesh.on_curve(vv) == curve_vertex;
  };
  const std::vector<std::uint32_t> interior =
      parallel_filter(std::uint32_t(0), nv, [&](std::uint32_t v) { return projected(v, false); });
  std::vector<std::uint32_t> on_boundary =
      parallel_filter(std::uint32_t(0), nv, [&](std::uint32_t v) { return projected(v, true); });

  // The interior vertices go in blocks, so the per-query scratch (positions, 64-byte hits) stays a few MB
  // instead of growing with the mesh: it was the largest allocation alive at the remesher's memory peak. Each
  // vertex's result depends only on its own query, so blocking changes nothing in the output.
  constexpr std::size_t kBlock = 32768;
  std::atomic<std::size_t> walked{0};
  std::atomic<std::size_t> fallbacks{0};
  std::atomic<std::size_t> facing{0};
  std::vector<Vec3> queries;
  std::vector<ClosestHit> hits;
  std::vector<std::uint8_t> settled;
  std::vector<std::uint32_t> open;
  if (hints) hints->resize(nv);
  for (std::size_t first = 0; first < interior.size(); first += kBlock) {
    const std::size_t count = std::min(kBlock, interior.size() - first);
    const std::uint32_t* block = interior.data() + first;
    // Filled in parallel (every entry written below before it is read): the block's serial copy and
    // clear were a visible part of the stage's serial time.
    queries.resize(count);
    hits.resize(count);
    parallel_for(
        std::size_t(0), count,
        [&](std::size_t i) {
          queries[i] = mesh.position(VertexId(block[i]));
          hits[i].face = FaceId();  // no hit yet (the only field read before one is found)
        },
        4096);
    if (options.mode == ProjectionMode::kClosestPoint) {
      // Warm start: walk from each vertex's previous face. The walk follows the surface, so it never jumps
      // to another sheet; it is kept when it settles close by on a face that faces the vertex's way.
      open.clear();
      if (hints) {
        settled.resize(count);
        const double trusted = 0.25 * max_ray;
        parallel_for(
            std::size_t(0), count,
            [&](std::size_t i) {
              const ClosestHit hit = reference.closest_point_near(queries[i], (*hints)[block[i]]);
              settled[i] = hit.valid() && hit.distance <= trusted && faces_along(reference, hit, normals[block[i]]);
              if (settled[i]) hits[i] = hit;
            },
            1024);
        open = parallel_filter(std::uint32_t(0), std::uint32_t(count), [&](std::uint32_t i) { return !settled[i]; });
        walked += count - open.size();
      } else {
        open.resize(count);
        for (std::uint32_t i = 0; i < count; ++i) open[i] = i;
      }
      // The others: the closest point among the faces that face the vertex's way, within max_ray (a vertex
      // moved by less than an edge length since it was on the surface). Only a vertex that has no such face
      // near it (a fold, a zero normal) takes the plain closest point.
      parallel_for(
          std::size_t(0), open.size(),
          [&](std::size_t k) {
            const std::size_t i = open[k];
            bool fell_back = false;
            hits[i] = reference.project(queries[i], normals[block[i]], max_ray, &fell_back);
            (fell_back ? fallbacks : facing).fetch_add(1, std::memory_order_relaxed);
          },
          256);
    }

    parallel_for(
        std::size_t(0), count,
        [&](std::size_t i) {
          const VertexId v(block[i]);
          if (options.mode == ProjectionMode::kNormalRay) {
            const Vec3& n = normals[v.idx()];
            if (n.squaredNorm() > 0) {
              if (const auto p = nearest_normal_hit(reference.triangles(), queries[i], n, max_ray)) {
                mesh.position(v) = *p;
                return;
              }
            }
            hits[i] = reference.triangles().closest_point(queries[i]);
            fallbacks.fetch_add(1, std::memory_order_relaxed);
          }
          const ClosestHit& hit = hits[i];
          if (!hit.valid() || !hit.point.allFinite()) return;  // never write a non-finite position
          mesh.position(v) = hit.point;
          if (hints) (*hints)[v.idx()] = hit.face;
        },
        1024);
  }
  stats.interior = interior.size();
  stats.walked = walked.load();
  stats.ray_fallbacks = fallbacks.load();
  stats.facing_queries = facing.load();

  if (boundary == BoundaryMode::kFixed)
    std::erase_if(on_boundary, [&](std::uint32_t v) { return mesh.is_boundary(VertexId(v)); });
  if (reference.boundary().num_segments() > 0 && !on_boundary.empty()) {
    std::vector<Vec3> bq(on_boundary.size());
    for (std::size_t i = 0; i < on_boundary.size(); ++i) bq[i] = mesh.position(VertexId(on_boundary[i]));
    std::vector<SegmentHit> bh(on_boundary.size());
    reference.boundary().closest_points(bq, bh);
    // A feature vertex whose closest curve point is farther than max_ray / 4 stays: that point is on another
    // curve (a neighbouring hole's rim, the far side of a fin), and going there made long edges and splits
    // run away (bench/README.md, "Features", "The curve projection's reach").
    // Farther than that, the point is still taken when it lies between the vertex's two curve neighbours
    // (in the lens of points no farther from either than they are from each other) and no farther than
    // the nearer of them: a split or a slide can put a vertex on a chord across a sharp turn of its curve,
    // that far off it, and left there it stayed off the surface for good (bench/README.md, "Features").
    const double reach = 0.25 * max_ray;
    const auto between_neighbours = [&](VertexId v, const SegmentHit& hit) {
      VertexId ends[2];
      if (feature_neighbors(mesh, v, ends) != 2) return false;
      const Vec3 &a = mesh.position(ends[0]), &b = mesh.position(ends[1]), &p = mesh.position(v);
      const double ab2 = (b - a).squaredNorm();
      const double nearer = std::min((p - a).norm(), (p - b).norm());
      return hit.distance <= nearer && (hit.point - a).squaredNorm() <= ab2 && (hit.point - b).squaredNorm() <= ab2;
    };
    for (std::size_t i = 0; i < on_boundary.size(); ++i) {
      const VertexId v(on_boundary[i]);
      if (!bh[i].valid()) continue;
      if (bh[i].distance > reach && !mesh.is_boundary(v) && !between_neighbours(v, bh[i])) continue;
      mesh.position(v) = bh[i].point;
    }
    stats.boundary = on_boundary.size();
  }
  return stats;
}

namespace {

/// The steps of a return that cannot go all the way: 1, 15/16, ..., 1/16 of the way to the surface.
constexpr int kReturnSteps = 16;

/// Whether moving v from p to q puts none of its edges that are inside [emin, emax] outside, adds no bad
/// edge and turns none of its faces over.
bool return_keeps_star(const Mesh& mesh, VertexId v, const Vec3& p, const Vec3& q, double emin, double emax) {
  const auto bad = [&](double l) { return l < emin || l > emax; };
  bool ok = true;
  int bad_before = 0, bad_after = 0;
  mesh.for_each_neighbor(v, [&](VertexId u) {
    const bool was = bad((mesh.position(u) - p).norm()), now = bad((mesh.position(u) - q).norm());
    bad_before += was;
    bad_after += now;
    if (!was && now) ok = false;
    return ok;
  });
  if (!ok || bad_after > bad_before) return false;
  mesh.for_each_face(v, [&](FaceId f) {
    Vec3 c[3], d[3];
    for (int k = 0; k < 3; ++k) {
      const VertexId w = mesh.face_vertex(f, k);
      c[k] = mesh.position(w);
      d[k] = w == v ? q : c[k];
    }
    if (!((c[1] - c[0]).cross(c[2] - c[0]).dot((d[1] - d[0]).cross(d[2] - d[0])) > 0)) ok = false;
    return ok;
  });
  return ok;
}

}  // namespace

ReturnStats return_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                double emin, double emax, bool whole_mesh_check) {
  ReturnStats stats;
  // Interior vertices and crease vertices (off the boundary): the free mode moves both off the surface.
  const auto movable = [&](VertexId v) {
    return !mesh.is_deleted(v) && !mesh.is_isolated(v) && !mesh.is_boundary(v) &&
           !(mesh.vertex_flags(v) & kVertexLocked);
  };
  // A crease vertex goes onto the input's crease (the curve polyline) when it lies within emax / 4 of it, as
  // in the iterations' projection: on the surface but beside its crease, its curve would be off the input's.
  struct Target {
    Vec3 point;
    double distance = 0;
    bool valid = false;
  };
  const bool curves = reference.boundary().num_segments() > 0;
  const auto target = [&](VertexId v) {
    if (curves && mesh.on_curve(v)) {
      const SegmentHit c = reference.boundary().closest_point(mesh.position(v));
      if (c.valid() && c.distance <= 0.25 * emax) return Target{c.point, c.distance, true};
    }
    const ClosestHit hit = reference.project(mesh.position(v), normals[v.idx()], emax);
    return Target{hit.point, hit.distance, hit.valid()};
  };
  const double tolerance = 1e-9 * emax;
  const std::vector<std::uint32_t> off =
      parallel_filter(std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t vi) {
        const VertexId v(vi);
        if (!movable(v)) return false;
        const Target hit = target(v);
        return hit.valid && hit.distance > tolerance;
      });
  stats.off_surface = off.size();
  std::vector<Vec3> before;
  if (whole_mesh_check) before.assign(mesh.positions().begin(), mesh.positions().end());
  // A return writes its own vertex and reads the positions within three rings of it (its star's checks, and
  // the corners of the faces within two rings that move_adds tests), so within three longest edges: the
  // returns run by cells wider than that (schedule_by_cells), the cells of a class in parallel.
  double longest = 0;
  if (!off.empty()) longest = edge_length_stats(mesh, emin, emax).max;
  const CellSchedule schedule = off.empty() || !(longest > 0) || !std::isfinite(longest)
                                    ? CellSchedule{}
                                    : schedule_by_cells(mesh.positions(), off, 3 * longest);
  std::vector<std::uint8_t> outcome(mesh.vertex_capacity(), 0);  // 0: stays, 1: all the way, 2: part of the way
  tbb::enumerable_thread_specific<LocalIntersections> checks([] { return LocalIntersections(2); });
  const auto try_return = [&](VertexId v, LocalIntersections& crossings) {
    // Found again rather than kept from the listing (40 bytes per vertex on a mesh whose every vertex is
    // off, as after relaxed iterations): v has not moved since, so it is the same point.
    const Target hit = target(v);
    if (!hit.valid || !hit.point.allFinite()) return;
    const Vec3 p = mesh.position(v), goal = hit.point;
    // All the way if it can; a crease vertex else the longest of the shorter steps towards the surface that
    // can. (An interior vertex part of the way back made the default runs no closer to their input: the
    // bunny at 1 % went from 0.439 % to 0.454 %, bench/README.md, "Partial returns".)
    const int steps = mesh.on_curve(v) ? kReturnSteps : 1;
    for (int step = 0; step < steps; ++step) {
      const Vec3 q = p + (1.0 - double(step) / kReturnSteps) * (goal - p);
      if (!return_keeps_star(mesh, v, p, q, emin, emax) || crossings.move_adds(mesh, v, p, q)) continue;
      mesh.position(v) = q;
      outcome[v.idx()] = step == 0 ? 1 : 2;
      return;
    }
  };
  if (schedule.items.empty()) {
    LocalIntersections& crossings = checks.local();
    for (const std::uint32_t vi : off) try_return(VertexId(vi), crossings);
  }
  for (std::size_t c = 0; c + 1 < schedule.class_offsets.size(); ++c)
    parallel_for(
        schedule.class_offsets[c], schedule.class_offsets[c + 1],
        [&](std::uint32_t k) {
          LocalIntersections& crossings = checks.local();
          for (const std::uint32_t vi : schedule.cell_items(k)) try_return(VertexId(vi), crossings);
        },
        1);
  std::vector<std::pair<std::uint32_t, bool>> moved;  // (vertex, all the way), ascending
  for (const std::uint32_t vi : off) {
    if (outcome[vi] == 0) continue;
    ++(outcome[vi] == 1 ? stats.returned : stats.partly_returned);
    if (whole_mesh_check) moved.emplace_back(vi, outcome[vi] == 1);
  }
  if (whole_mesh_check && !moved.empty() && revert_new_crossings(mesh, before) > 0)
    for (const auto& [vi, whole] : moved)
      if (mesh.position(VertexId(vi)) == before[vi]) {
        ++stats.reverted;
        --(whole ? stats.returned : stats.partly_returned);
      }
  return stats;
}

std::size_t fit_curves(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax, bool whole_mesh_check) {
  const SegmentBvh& curves = reference.boundary();
  if (curves.num_segments() == 0) return 0;
  const double reach = 0.25 * emin, tolerance = 1e-9 * emax;
  std::vector<Vec3> move(mesh.vertex_capacity(), Vec3::Zero());
  const std::vector<std::uint32_t> candidates =
      parallel_filter(std::uint32_t(0), mesh.vertex_capacity(), [&](std::uint32_t vi) {
        const VertexId v(vi);
        if (mesh.is_deleted(v) || mesh.is_isolated(v) || mesh.is_boundary(v) ||
            !(mesh.vertex_flags(v) & kVertexFeature) || (mesh.vertex_flags(v) & kVertexLocked))
          return false;
        VertexId ends[2];
        if (feature_neighbors(mesh, v, ends) != 2) return false;
        Vec3 sum = Vec3::Zero();
        for (const VertexId a : ends) {
          const Vec3 mid = 0.5 * (mesh.position(v) + mesh.position(a));
          const SegmentHit hit = curves.closest_point(mid);
          if (!hit.valid() || hit.distance > reach) return false;  // another curve's, or none near
          sum += hit.point - mid;
        }
        move[vi] = 0.25 * sum;
        return move[vi].norm() > tolerance;
      });
  LocalIntersections crossings(2);
  std::vector<Vec3> before;
  if (whole_mesh_check) before.assign(mesh.positions().begin(), mesh.positions().end());
  std::vector<std::uint32_t> moved;
  for (const std::uint32_t vi : candidates) {
    const VertexId v(vi);
    const Vec3 p = mesh.position(v), q = p + move[vi];
    if (!return_keeps_star(mesh, v, p, q, emin, emax) || crossings.move_adds(mesh, v, p, q)) continue;
    mesh.position(v) = q;
    moved.push_back(vi);
  }
  if (!whole_mesh_check || moved.empty() || revert_new_crossings(mesh, before) == 0) return moved.size();
  return std::size_t(
      std::ranges::count_if(moved, [&](std::uint32_t vi) { return mesh.position(VertexId(vi)) != before[vi]; }));
}

}  // namespace evenmesh
