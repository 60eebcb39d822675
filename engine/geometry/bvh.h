#pragma once
// Closest-point and ray queries on a snapshot of a triangle mesh (TriangleBvh) and closest-point queries on
// a set of segments (SegmentBvh), both accelerated by Embree 3. Embree is an implementation detail: this
// header does not include it, and only engine/geometry/bvh.cpp does.
// Design: docs/architecture.md, "BVH".

#include "engine/core/types.h"
#include "engine/mesh/soup.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

namespace evenmesh {

class Mesh;

/// Coordinates (of the data and of queries) must be finite with |x| <= kMaxBvhCoordinate, so that their
/// squares stay far from the float range Embree works in.
inline constexpr double kMaxBvhCoordinate = 1e15;

/// A segment as two vertex indices; the parameter t of a SegmentHit runs from the first to the second.
using Segment = std::array<std::uint32_t, 2>;

/// Result of a closest-point query on triangles. When there are no triangles, face is invalid, distance is
/// +infinity and point / barycentric are NaN.
struct ClosestHit {
  Vec3 point;        ///< closest point on the surface (double precision)
  Vec3 barycentric;  ///< weights of the face's corners 0, 1, 2 (non-negative, sum 1)
  FaceId face;       ///< the face containing point (a mesh FaceId for from_mesh(), else the triangle index)
  double distance = 0;

  [[nodiscard]] bool valid() const { return face.valid(); }
};

/// Result of a ray cast: the hit point is origin + t·direction (t in units of |direction|).
struct RayHit {
  double t;
  FaceId face;
  Vec3 barycentric;  ///< weights of the face's corners 0, 1, 2
};

/// Memory Embree reports through its device memory monitor (bytes), for this object's device only.
/// current_bytes: held now (BVH nodes, primitives, builder caches); peak_bytes: the maximum since construction
/// (the build's peak). Neither includes our own copies (see memory_bytes()).
struct EmbreeMemory {
  std::int64_t current_bytes = 0;
  std::int64_t peak_bytes = 0;
};

/// Closest points and ray casts on a triangle mesh snapshot. The object owns its own copy of the data
/// (double positions and index triples) or shares an immutable soup, and holds the cluster order (4 bytes
/// per triangle) and its own Embree device and scene (a fixed cost per object, however small the data).
/// Degenerate (zero-area) triangles are allowed; they behave like their edges.
///
/// Precision: Embree traverses in single precision, but every distance, point, barycentric coordinate and
/// ray parameter reported is computed in double precision from the data given (our copy, or a shared soup).
///
/// Tie rule and determinism: the answer is the lexicographic minimum over all primitives of (squared
/// distance, primitive index), each squared distance computed by the kernels of
/// engine/geometry/brute_force.h. Ties between primitives at exactly equal distance (a query whose closest
/// point is a shared vertex, for instance) therefore go to the smallest primitive index, which is also the
/// smallest FaceId. The results are exactly those of the brute-force twins (same point, same face, same
/// distance, bit for bit), for any thread count, with or without hints, singly or in batches, although the
/// BVH itself may differ between runs and thread counts.
///
/// Thread safety: construction runs Embree's parallel build on the calling thread's TBB arena (wrap it in
/// run_with_threads() to bound its threads; no process-wide thread limit is ever set). Once built, all
/// const member functions may be called concurrently from any number of threads; batches run in parallel in
/// the calling arena. Move-only; a moved-from object may only be destroyed or assigned to.
///
/// Errors: invalid input (an index out of range, a non-finite coordinate or one beyond kMaxBvhCoordinate,
/// more than 2^32 - 2 primitives, mismatched span sizes) throws InputError; an error reported by Embree (out
/// of memory, unsupported CPU, ...) throws Error with Embree's message.
class TriangleBvh {
 public:
  /// Builds the BVH over `triangles` (vertex-index triples into `positions`). Face ids reported are the
  /// triangle indices. Only positions referenced by a triangle are checked and used. O(n log n), parallel.
  TriangleBvh(std::span<const Vec3> positions, std::span<const Triangle> triangles);

  /// The same over `soup`, shared instead of copied: the BVH keeps it alive and reads it, so the caller must
  /// not change it (for example the soup of a MeshSnapshot, which is immutable). Saves the 24 bytes per
  /// vertex and 12 per triangle of the copy when the caller keeps the same data anyway.
  explicit TriangleBvh(std::shared_ptr<const TriangleSoup> soup);

  /// Builds the BVH over the live (not deleted) faces of mesh. Face ids reported and accepted as hints are
  /// the mesh's FaceIds. The mesh need not be valid in any other sense; it is not referenced afterwards.
  static TriangleBvh from_mesh(const Mesh& mesh);

  ~TriangleBvh();
  TriangleBvh(TriangleBvh&&) noexcept;
  TriangleBvh& operator=(TriangleBvh&&) noexcept;
  TriangleBvh(const TriangleBvh&) = delete;
  TriangleBvh& operator=(const TriangleBvh&) = delete;

  /// Number of triangles in the BVH.
  [[nodiscard]] std::size_t num_triangles() const;

  /// The closest point of the surface to q, with the tie rule of the class comment. Thread-safe.
  [[nodiscard]] ClosestHit closest_point(const Vec3& q) const;

  /// The same result, bit for bit, warm-started from the distance to face `hint` (typically the face found
  /// for this point last time). An invalid hint, or one that names no face of the BVH (out of range, a
  /// deleted mesh face), is ignored. Thread-safe.
  [[nodiscard]] ClosestHit closest_point(const Vec3& q, FaceId hint) const;

  /// The closest point to q among the triangles that face `direction` (unit normal n with
  /// n·direction >= min_cos·|direction|; degenerate triangles never do) and lie within max_distance of q
  /// (may be +infinity). An invalid hit when there is none. Same precision and tie rule as closest_point().
  /// A projection uses it so that a point is never taken to a sheet facing the other way (the far side of a
  /// thin part). Thread-safe.
  [[nodiscard]] ClosestHit closest_point_facing(const Vec3& q, const Vec3& direction, double min_cos,
                                                double max_distance) const;

  /// Batch version: out[i] = closest_point(queries[i]) or closest_point(queries[i], hints[i]), bit for bit.
  /// hints is empty or has one entry per query; out must have one entry per query. Runs in parallel in the
  /// calling arena, visiting the queries in Morton (Z-order) order of their positions for cache locality;
  /// results go back in the caller's order. Deterministic for any thread count. Queries are validated
  /// before any work starts.
  void closest_points(std::span<const Vec3> queries, std::span<ClosestHit> out,
                      std::span<const FaceId> hints = {}) const;

  /// The first hit of the ray origin + t·direction with t in [t_near, t_far] (t_far may be +infinity), or
  /// nullopt. Both sides of a triangle are hit. Every hit is computed in double precision
  /// (detail::ray_candidate), and the result is the minimum of (t, face) over all triangles hit, exactly as
  /// brute_force_intersect() gives it (barycentric coordinates clamped to the triangle). direction must be
  /// finite and non-zero, 0 <= t_near <= t_far. Thread-safe.
  [[nodiscard]] std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction, double t_near,
                                                double t_far) const;

  /// Bytes held by our own arrays (capacity; a shared soup is not ours). Embree's memory is not included:
  /// see embree_memory().
  [[nodiscard]] std::size_t memory_bytes() const;
  /// What Embree reports for this object's device (BVH and build memory).
  [[nodiscard]] EmbreeMemory embree_memory() const;

  /// The data the BVH was built on (double positions; triangles in primitive order). For from_mesh() on a
  /// mesh without deleted faces, primitive i is mesh face i. Lets callers evaluate triangles without a copy.
  [[nodiscard]] std::span<const Vec3> positions() const;
  [[nodiscard]] std::span<const Triangle> triangles() const;
  /// The triangle of a face id as reported in ClosestHit::face (the same id space as the hints).
  /// Precondition: f is a face of the source that is not deleted.
  [[nodiscard]] const Triangle& triangle_of(FaceId f) const;

 private:
  struct Impl;
  explicit TriangleBvh(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Result of a closest-point query on segments. When there are no segments, segment is kInvalidIndex,
/// distance is +infinity and point / t are NaN.
struct SegmentHit {
  Vec3 point;
  std::uint32_t segment = kInvalidIndex;  ///< index into the segments the BVH was built from
  double t = 0;                           ///< point = (1 - t)·p[seg[0]] + t·p[seg[1]] (up to rounding), t in [0, 1]
  double distance = 0;

  [[nodiscard]] bool valid() const { return segment != kInvalidIndex; }
};

/// Closest points on a set of segments (for example a boundary polyline), built on an Embree user geometry.
/// Same precision, determinism (ties go to the smallest segment index), thread-safety and error rules as
/// TriangleBvh. The object copies the segment end points; the inputs are not referenced afterwards. An empty
/// segment set is allowed. Zero-length segments are allowed (they behave like points, t = 0).
class SegmentBvh {
 public:
  SegmentBvh(std::span<const Vec3> positions, std::span<const Segment> segments);

  ~SegmentBvh();
  SegmentBvh(SegmentBvh&&) noexcept;
  SegmentBvh& operator=(SegmentBvh&&) noexcept;
  SegmentBvh(const SegmentBvh&) = delete;
  SegmentBvh& operator=(const SegmentBvh&) = delete;

  [[nodiscard]] std::size_t num_segments() const;

  /// The closest point of the segments to q (invalid result when there are none). Thread-safe.
  [[nodiscard]] SegmentHit closest_point(const Vec3& q) const;

  /// Batch version, bit for bit equal to closest_point() per query; parallel, Morton-ordered, deterministic.
  void closest_points(std::span<const Vec3> queries, std::span<SegmentHit> out) const;

  /// Bytes held by our own arrays (capacity). Embree's memory is not included: see embree_memory().
  [[nodiscard]] std::size_t memory_bytes() const;
  [[nodiscard]] EmbreeMemory embree_memory() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evenmesh
