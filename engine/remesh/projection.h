#pragma once
// Projection (ALGORITHM.md §4.5): interior vertices move to their closest point on the reference surface;
// where that point lies on a sheet facing away from the vertex (a thin part), a ray along the vertex normal
// (both directions, nearer hit) is used instead. Boundary vertices move to their closest point on the
// reference boundary polyline. Locked vertices stay.
//
// Parallel (Embree point queries in Morton order); deterministic for any thread count.

#include "engine/geometry/bvh.h"
#include "engine/mesh/mesh.h"
#include "engine/remesh/options.h"

#include <vector>

namespace evenmesh {

/// A snapshot of a mesh prepared for projection: its triangles' BVH, face normals, and its boundary polyline.
class ReferenceSurface {
 public:
  /// Builds from the live faces of `mesh` (which is not referenced afterwards).
  explicit ReferenceSurface(const Mesh& mesh);

  [[nodiscard]] const TriangleBvh& triangles() const { return triangles_; }
  [[nodiscard]] const SegmentBvh& boundary() const { return boundary_; }
  /// Unit normal of the reference face (FaceId as reported by triangles()), in single precision: it only
  /// decides which side of a sheet a vertex is on.
  [[nodiscard]] Vec3 face_normal(FaceId f) const { return face_normals_[f.idx()].cast<double>(); }
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  TriangleBvh triangles_;
  SegmentBvh boundary_;
  std::vector<Vec3f> face_normals_;
};

struct ProjectionStats {
  std::size_t interior = 0;       ///< interior vertices projected
  std::size_t boundary = 0;       ///< boundary vertices projected onto the boundary polyline
  std::size_t ray_fallbacks = 0;  ///< vertices placed by the normal ray instead of the closest point
};

/// Projects the vertices of `mesh` onto `reference`. `normals` are the current unit vertex normals
/// (one per vertex slot). max_ray bounds the normal rays of ProjectionMode::kNormalRay (typically an edge
/// length: a vertex is never farther than that from the surface it was on).
ProjectionStats project_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                     const ProjectionOptions& options, BoundaryMode boundary, double max_ray);

}  // namespace evenmesh
