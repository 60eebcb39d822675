#pragma once
// Projection: interior vertices move to their closest point on the reference surface among the faces that
// face the way of the vertex normal, so that a vertex near a thin part never lands on the sheet behind it;
// curve vertices move onto the reference's boundary and feature polyline.
// Design: docs/method.md §2.4 and "Fidelity to the input".

#include "engine/geometry/bvh.h"
#include "engine/mesh/mesh.h"
#include "engine/mesh/snapshot.h"
#include "engine/remesh/options.h"

#include <memory>
#include <vector>

namespace evenmesh {

/// A snapshot of a mesh prepared for projection: its triangles' BVH, face normals, and its boundary polyline.
class ReferenceSurface {
 public:
  /// Builds from the live faces of `mesh` (which is not referenced afterwards).
  explicit ReferenceSurface(const Mesh& mesh);
  /// The same surface, sharing the positions and triangles of `snapshot` instead of copying them (36 bytes
  /// per face that the caller keeps anyway); the mesh supplies the twins. Precondition:
  /// `mesh` has no garbage and its faces are the snapshot's, in order and with the same corners (as for
  /// MeshSnapshot(mesh), or for snapshot.restore()); the face count is checked.
  ReferenceSurface(const Mesh& mesh, const MeshSnapshot& snapshot);
  /// The same surface again without its mesh: the snapshot's positions and triangles and the twins of an
  /// earlier ReferenceSurface(mesh, snapshot) (its twins()), both shared; the boundary is read from the
  /// twins. Lets a caller drop a reference and rebuild it later for 12 bytes per face, instead of
  /// restoring a whole mesh.
  ReferenceSurface(const MeshSnapshot& snapshot, std::shared_ptr<const std::vector<std::uint32_t>> twins);

  [[nodiscard]] const TriangleBvh& triangles() const { return triangles_; }
  /// The curve polyline: the reference's boundary edges and feature edges (kEdgeFeature).
  [[nodiscard]] const SegmentBvh& boundary() const { return boundary_; }
  /// Unit normal of the reference face (FaceId as reported by triangles()). Computed from the triangle when
  /// asked (it only decides which side of a sheet a vertex is on, once per projected vertex): storing it
  /// cost 12 bytes per face of every reference.
  [[nodiscard]] Vec3 face_normal(FaceId f) const;
  /// Bytes of the arrays this surface holds (the twins, shared or not; a shared soup is its owner's) and
  /// of its Embree BVHs.
  [[nodiscard]] std::size_t memory_bytes() const;
  /// Halfedge twins in primitive order (halfedge 3f + i of primitive f; kInvalidIndex on a boundary), shared;
  /// null when the mesh had garbage (then closest_point_near() always gives up).
  [[nodiscard]] const std::shared_ptr<const std::vector<std::uint32_t>>& twins() const { return twins_; }

  /// The closest point to p in the surface neighbourhood of face `start`: from start, move to the face
  /// across an edge or around a vertex while the closest point lies on that edge or vertex and the neighbour
  /// is strictly closer; stop at a face whose closest point is interior (a local minimum). Returns an invalid
  /// hit if no local minimum was reached in max_steps moves. Used to project a vertex that moved a little
  /// since it was last projected onto `start`: it is several times cheaper than a BVH query and, unlike a
  /// global query, never jumps to another sheet of a thin part. Thread-safe.
  [[nodiscard]] ClosestHit closest_point_near(const Vec3& p, FaceId start, int max_steps = 16) const;

  /// The projection rule for one point with vertex normal n: the closest point among the faces facing n's
  /// way within max_distance (TriangleBvh::closest_point_facing); the plain closest point when n is zero or
  /// no such face is there (then *fell_back is set, when given). Thread-safe.
  [[nodiscard]] ClosestHit project(const Vec3& p, const Vec3& n, double max_distance, bool* fell_back = nullptr) const;

 private:
  TriangleBvh triangles_;
  SegmentBvh boundary_;
  std::shared_ptr<const std::vector<std::uint32_t>> twins_;  // see twins()
};

struct ProjectionStats {
  std::size_t interior = 0;        ///< interior vertices projected
  std::size_t walked = 0;          ///< of which by the neighbourhood walk from their hint (no BVH query)
  std::size_t boundary = 0;        ///< boundary vertices projected onto the boundary polyline
  std::size_t facing_queries = 0;  ///< placed by the BVH's closest point among the faces facing their normal
  std::size_t ray_fallbacks = 0;   ///< kClosestPoint: placed by the plain closest point (no facing face within
                                   ///< max_ray); kNormalRay: by the closest point where no ray hit
};

/// Projects the vertices of `mesh` onto `reference`. `normals` are the current unit vertex normals
/// (one per vertex slot). max_ray bounds the normal rays of ProjectionMode::kNormalRay (typically an edge
/// length: a vertex is never farther than that from the surface it was on).
///
/// kClosestPoint: `hints` (optional, one reference face per vertex slot, invalid where unknown) warm-start the
/// search: a vertex with a hint is projected by ReferenceSurface::closest_point_near from it, and only falls
/// back to the BVH when that walk does not settle, ends farther than max_ray / 4 from the surface or on a
/// face facing away from the vertex normal. The BVH query takes the closest point among the facing faces
/// within max_ray; a vertex with none there (a zero normal, a fold) takes the plain closest point. On return
/// the hints hold the faces the vertices were projected onto. Curve vertices go to the closest point of the
/// reference's curve polyline; a feature vertex only when that point lies within max_ray / 4. Locked
/// vertices stay. Parallel (Embree point queries in Morton order); deterministic for any thread count.
ProjectionStats project_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                     const ProjectionOptions& options, BoundaryMode boundary, double max_ray,
                                     std::vector<FaceId>* hints = nullptr);

struct ReturnStats {
  std::size_t off_surface = 0;      ///< vertices (off the boundary) farther than 1e-9·emax from the reference before
  std::size_t returned = 0;         ///< of which moved back onto it
  std::size_t partly_returned = 0;  ///< of which moved only part of the way (the rest would break the checks)
  std::size_t reverted = 0;         ///< returns (whole or partial) put back by the whole-mesh check
};

/// After stages that move vertices off the reference (the tangent pass, the free passes): moves each vertex off
/// the boundary (interior or on a crease) that lies off the reference back to its projection onto the surface
/// (as project_to_reference() finds it for an interior vertex, without hints; a crease vertex onto the
/// reference's curve polyline instead when that lies within emax / 4), but only where that puts none
/// of its edges that are inside [emin, emax] outside, adds no bad edge, folds no face and adds no
/// intersecting face pair within two rings of it (LocalIntersections); where the whole way does not, a
/// crease vertex goes the longest of 15/16, 14/16, ..., 1/16 of it that does. The returns run by
/// cells of a grid wider than three of the mesh's longest edges (schedule_by_cells), the vertices of a cell
/// in ascending id order, the cells of each of the 8 classes in parallel: a vertex sees the new positions of
/// the classes before its own and of its cell's vertices before it, and the result does not depend on the
/// thread count.
/// With whole_mesh_check, the whole mesh's crossings are counted afterwards and the returns that made a new
/// pair, however far in rings, are put back (revert_new_crossings; counted in ReturnStats::reverted and not
/// as returned).
ReturnStats return_to_reference(Mesh& mesh, const ReferenceSurface& reference, const std::vector<Vec3>& normals,
                                double emin, double emax, bool whole_mesh_check = false);

/// The curve fit: a crease whose vertices all lie on the input's crease polyline has chords for edges,
/// which cut inside every bend of it (a hole's rim at the interval's length: by up to 0.06 of an edge on the
/// cheese). Each crease vertex (two feature edges, off the boundary, not locked) moves by a quarter of the
/// sum of its two edges' sagitta vectors (from an edge's midpoint to the closest point of the reference's
/// curve polyline, when within emin / 4), so that the curve straddles the input's: half the chords' gap,
/// the vertices as far on the other side. The moves are computed on the positions as found, then made in
/// ascending id order where they keep the star as return_to_reference requires (interval, no face turned
/// over, no new intersecting pair within two rings; with whole_mesh_check also none farther).
/// Deterministic. Returns the number of crease vertices moved.
std::size_t fit_curves(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                       bool whole_mesh_check = false);

}  // namespace evenmesh
