#pragma once
// Self-intersections of a triangle surface: the intersecting face pairs, counted as CGAL's
// Polygon_mesh_processing::self_intersections() counts them, and a static index that answers the same
// question for one new triangle (so that an operation can be refused before it folds the surface).
// Design: docs/architecture.md, "Self-intersections".

#include "engine/core/types.h"
#include "engine/mesh/soup.h"

#include <array>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

namespace evenmesh {

class Mesh;

/// Coordinates must be finite with |x| <= kMaxSelfIntersectionCoordinate (else InputError). The exact
/// stage of the predicates also assumes that no product underflows, i.e. non-zero coordinates above about
/// 1e-100 in magnitude.
inline constexpr double kMaxSelfIntersectionCoordinate = 1e30;

/// Two faces that intersect, first <= second; first == second names a degenerate face.
struct FacePair {
  FaceId first, second;
  auto operator<=>(const FacePair&) const = default;
};

struct SelfIntersectionOptions {
  /// Pairs listed in SelfIntersections::pairs (the smallest ones); the counts are exact whatever the cap.
  /// 0 lists none and keeps no pair in memory.
  std::size_t max_listed_pairs = std::numeric_limits<std::size_t>::max();
};

struct SelfIntersections {
  std::uint64_t intersecting_pairs = 0;  ///< unordered pairs of distinct non-degenerate faces that intersect
  std::uint64_t degenerate_faces = 0;    ///< faces that is_degenerate_triangle() calls degenerate
  /// The pairs in ascending order (FacePair's <=>), (f, f) for each degenerate face f, truncated to
  /// SelfIntersectionOptions::max_listed_pairs. Face ids as in the input (mesh FaceIds, triangle indices).
  std::vector<FacePair> pairs;

  /// CGAL's count: the intersecting pairs plus one per degenerate face.
  [[nodiscard]] std::uint64_t count() const { return intersecting_pairs + degenerate_faces; }
  [[nodiscard]] bool truncated() const { return pairs.size() < count(); }
};

/// The self-intersections of the triangles of a soup (face ids are the triangle indices; duplicated and
/// non-manifold faces are fine). Pairs are decided by faces_intersect(). Degenerate faces
/// (is_degenerate_triangle(), including a repeated vertex id) are treated as CGAL treats them: each is
/// reported once, as the pair (f, f), and takes no part in any pair test, so count() is the length of CGAL's
/// output for the same mesh.
///
/// O(n log n), parallel. The count and the list (sorted; the first max_listed_pairs pairs of the complete
/// sorted list) do not depend on the thread count or the scheduling. Re-entrant; the parallel loops run in
/// the calling thread's TBB arena (bound it with run_with_threads()). A vertex index out of range, a
/// referenced coordinate that is not finite or beyond kMaxSelfIntersectionCoordinate, or more than
/// 2^32 - 2 faces throws InputError.
SelfIntersections find_self_intersections(const TriangleSoup& soup, const SelfIntersectionOptions& options = {});

/// The same on spans (triangles index positions).
SelfIntersections find_self_intersections(std::span<const Vec3> positions, std::span<const Triangle> triangles,
                                          const SelfIntersectionOptions& options = {});

/// The same over the live (not deleted) faces of a mesh; face ids are its FaceIds and vertex ids its VertexIds.
/// The mesh need not be valid in any other sense.
SelfIntersections find_self_intersections(const Mesh& mesh, const SelfIntersectionOptions& options = {});

/// Whether triangle abc is degenerate: its corners are collinear or coincide (exactly: every component of
/// (b - a) × (c - a) is zero).
[[nodiscard]] bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c);

/// Whether two non-degenerate triangles p and q with vertex ids p_ids and q_ids (equal ids must name equal
/// positions) intersect, by the number of vertex ids they share:
///   - none: when their closed triangles meet (touching counts);
///   - one: when they meet anywhere besides it, i.e. when the edge of one opposite the shared vertex meets
///     the other triangle;
///   - two (a shared edge): only when they fold onto each other, i.e. the opposite vertex of one lies in the
///     plane of the other, on the same side of the edge as its own opposite vertex;
///   - three (the same triangle twice): always.
/// Sharing is by id, not by position: two faces that touch at a duplicated vertex (equal positions,
/// different ids, as in an unwelded STL soup) intersect. Every decision is the exact sign of an orientation
/// determinant of the given points. Symmetric: the order of p and q does not matter.
[[nodiscard]] bool faces_intersect(const std::array<Vec3, 3>& p, const Triangle& p_ids, const std::array<Vec3, 3>& q,
                                   const Triangle& q_ids);

/// Whether the pair of faces `a` and `b` (vertex ids into `positions`) is one that find_self_intersections()
/// would list for these positions: for the same face (`a == b` as a pair (f, f)), whether it is degenerate;
/// for two faces, whether both are non-degenerate and faces_intersect(). For checking, pair by pair, whether
/// pairs found after a change were there before it, without counting the whole surface again.
[[nodiscard]] bool is_listed_pair(std::span<const Vec3> positions, const Triangle& a, const Triangle& b,
                                  bool same_face);

namespace detail {
/// Exact sign of det[a-d; b-d; c-d] (positive when d lies below the plane of abc, abc counter-clockwise seen
/// from above): +1, -1 or 0. Coordinates as for find_self_intersections().
[[nodiscard]] int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// The exact stage alone (what orient3d() falls back to), for tests.
[[nodiscard]] int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
/// Exact sign of (a - c) × (b - c) in the plane (positive: abc counter-clockwise).
[[nodiscard]] int orient2d(double ax, double ay, double bx, double by, double cx, double cy);
[[nodiscard]] int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);
}  // namespace detail

/// A static index of the faces of a surface, built once, for "would this new triangle intersect the
/// surface?" queries (the remesher refusing an operation). It copies the positions and the faces as they
/// are at construction and never sees later changes: the caller passes the triangle an operation would
/// create and lists, as `ignored`, every indexed face that the operation removes or whose corners it moves
/// (they are no longer part of the surface the new triangle must not cross). New triangles of the same
/// operation are tested against each other with faces_intersect().
///
/// A query corner counts as the indexed vertex with the same id only when it also has the indexed position
/// exactly; a moved vertex is therefore a new point (and a face around it that is not ignored will usually
/// be reported, as it should be). Ids of vertices that are not in the index (new vertices) may be any value
/// that is not a valid index, e.g. kInvalidIndex. Degenerate indexed faces are never reported; a degenerate
/// query triangle intersects (it would be a self-intersection by the rule of find_self_intersections()).
///
/// Const members may be called concurrently. Construction throws InputError on the inputs
/// find_self_intersections() refuses.
class SelfIntersectionIndex {
 public:
  /// Over the triangles of `soup` (face ids are triangle indices, vertex ids position indices).
  explicit SelfIntersectionIndex(const TriangleSoup& soup);
  /// Over the live faces of `mesh` (its FaceIds and VertexIds). The mesh is not referenced afterwards.
  explicit SelfIntersectionIndex(const Mesh& mesh);

  ~SelfIntersectionIndex();
  SelfIntersectionIndex(SelfIntersectionIndex&&) noexcept;
  SelfIntersectionIndex& operator=(SelfIntersectionIndex&&) noexcept;
  SelfIntersectionIndex(const SelfIntersectionIndex&) = delete;
  SelfIntersectionIndex& operator=(const SelfIntersectionIndex&) = delete;

  [[nodiscard]] std::size_t num_faces() const;

  /// Whether the triangle with these corners and vertex ids is degenerate or intersects an indexed face
  /// that is not in `ignored` (a short list: it is scanned linearly). Stops at the first such face. Corners
  /// must be finite with |x| <= kMaxSelfIntersectionCoordinate (else InputError). Thread-safe.
  [[nodiscard]] bool intersects(const std::array<Vec3, 3>& corners, const std::array<VertexId, 3>& vertices,
                                std::span<const FaceId> ignored = {}) const;

  /// Every indexed face, not in `ignored`, that the triangle intersects, in ascending order; empty for a
  /// degenerate triangle (check is_degenerate_triangle() for that).
  [[nodiscard]] std::vector<FaceId> intersecting_faces(const std::array<Vec3, 3>& corners,
                                                       const std::array<VertexId, 3>& vertices,
                                                       std::span<const FaceId> ignored = {}) const;

  /// Bytes held (capacity of the copies and of the tree).
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace evenmesh
