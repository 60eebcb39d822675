#include "engine/remesh/projection.h"

#include "engine/core/parallel.h"
#include "engine/geometry/normals.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

namespace evenmesh {
namespace {

SegmentBvh boundary_polyline(const Mesh& mesh) {
  std::vector<Segment> segments;
  for (std::uint32_t hi = 0; hi < mesh.halfedge_capacity(); ++hi) {
    const HalfedgeId h(hi);
    if (!mesh.is_deleted(h) && mesh.is_boundary(h))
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

}  // namespace

ReferenceSurface::ReferenceSurface(const Mesh& mesh)
    : triangles_(TriangleBvh::from_mesh(mesh)), boundary_(boundary_polyline(mesh)), face_normals_(mesh.face_capacity()) {
  parallel_for(std::uint32_t(0), mesh.face_capacity(), [&](std::uint32_t f) {
    face_normals_[f] = mesh.is_deleted(FaceId(f)) ? Vec3f(Vec3f::Zero()) : Vec3f(evenmesh::face_normal(mesh, FaceId(f)).cast<float>());
  }, 4096);
}

std::size_t ReferenceSurface::memory_bytes() const {
  const EmbreeMemory t = triangles_.embree_memory(), b = boundary_.embree_memory();
  return triangles_.memory_bytes() + boundary_.memory_bytes() + std::size_t(std::max<std::int64_t>(0, t.current_bytes)) +
         std::size_t(std::max<std::int64_t>(0, b.current_bytes)) + face_normals_.capacity() * sizeof(Vec3f);
}

ProjectionStats project_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                     const ProjectionOptions& options, BoundaryMode boundary, double max_ray) {
  ProjectionStats stats;
  const std::uint32_t nv = mesh.vertex_capacity();
  // Partition the live vertices into interior and boundary queries (ascending ids: deterministic).
  std::vector<std::uint32_t> interior, on_boundary;
  for (std::uint32_t v = 0; v < nv; ++v) {
    const VertexId vv(v);
    if (mesh.is_deleted(vv) || mesh.is_isolated(vv) || (mesh.vertex_flags(vv) & kVertexLocked)) continue;
    (mesh.is_boundary(vv) ? on_boundary : interior).push_back(v);
  }

  std::vector<Vec3> queries(interior.size());
  for (std::size_t i = 0; i < interior.size(); ++i) queries[i] = mesh.position(VertexId(interior[i]));
  std::vector<ClosestHit> hits(interior.size());
  if (options.mode == ProjectionMode::kClosestPoint) reference.triangles().closest_points(queries, hits);

  std::atomic<std::size_t> fallbacks{0};
  parallel_for(std::size_t(0), interior.size(), [&](std::size_t i) {
    const VertexId v(interior[i]);
    const Vec3& n = normals[v.idx()];
    if (options.mode == ProjectionMode::kNormalRay) {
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
    if (!hit.valid()) return;
    if (options.mode == ProjectionMode::kClosestPoint && n.dot(reference.face_normal(hit.face)) < 0) {
      // A thin part: the nearest sheet faces away. The right sheet is along the normal, and not much farther
      // than the back-facing one.
      if (const auto p = nearest_normal_hit(reference.triangles(), queries[i], n, 2 * hit.distance)) {
        mesh.position(v) = *p;
        fallbacks.fetch_add(1, std::memory_order_relaxed);
        return;
      }
    }
    mesh.position(v) = hit.point;
  }, 1024);
  stats.interior = interior.size();
  stats.ray_fallbacks = fallbacks.load();

  if (boundary == BoundaryMode::kResample && reference.boundary().num_segments() > 0 && !on_boundary.empty()) {
    std::vector<Vec3> bq(on_boundary.size());
    for (std::size_t i = 0; i < on_boundary.size(); ++i) bq[i] = mesh.position(VertexId(on_boundary[i]));
    std::vector<SegmentHit> bh(on_boundary.size());
    reference.boundary().closest_points(bq, bh);
    for (std::size_t i = 0; i < on_boundary.size(); ++i)
      if (bh[i].valid()) mesh.position(VertexId(on_boundary[i])) = bh[i].point;
    stats.boundary = on_boundary.size();
  }
  return stats;
}

}  // namespace evenmesh
