#pragma once
// Self-intersections around a local change of the mesh, for the stages that change a few faces at a time
// (the interval enforcement's trials) and must not leave the surface crossing itself there.
// Design: docs/method.md, "Fidelity to the input" (no self-intersection created).

#include "engine/geometry/self_intersection.h"
#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"
#include "engine/mesh/topology.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

/// A face as a change would leave it: its corners' ids (VertexIds) and positions.
struct LocalFace {
  Triangle ids;
  std::array<Vec3, 3> corners;
};

/// Counts intersecting face pairs (the rule of faces_intersect(), degenerate faces counted once each) in the
/// neighbourhood of a few seed vertices: the faces with a corner within `rings` rings of a seed. Pairs that
/// intersect across a greater ring distance are not seen, which is what makes it cheap; on remeshed
/// surfaces almost every crossing a local change makes lies within two rings of it. Not thread-safe (it
/// keeps its scratch); deterministic.
class LocalIntersections {
 public:
  explicit LocalIntersections(int rings = 3) : rings_(rings) {}

  /// The pairs among the faces around `seeds` as the mesh is now.
  int count(const Mesh& mesh, std::span<const VertexId> seeds) { return count_among(faces_around(mesh, seeds)); }

  /// The faces around `seeds` as they are now: a cheap record of a neighbourhood about to change, to be
  /// counted (count_among) only if the change leaves crossings.
  std::vector<LocalFace> faces_around(const Mesh& mesh, std::span<const VertexId> seeds);

  /// The intersecting pairs among `faces`.
  static int count_among(const std::vector<LocalFace>& faces);

  /// The pairs the faces around `seeds` would have if the faces `replaced` (around the seeds) were
  /// replaced by `added`: those among `added`, and those between `added` and the other faces around the
  /// seeds. Compare it with the same call whose `added` are the replaced faces as they are now.
  int count_replacement(const Mesh& mesh, std::span<const VertexId> seeds, std::span<const FaceId> replaced,
                        std::span<const LocalFace> added);

  /// Whether replacing the faces `replaced` around `seeds` (which are `before` now) by `after` would leave
  /// more intersecting pairs there: count_replacement(after) > count_replacement(before), with the
  /// neighbourhood gathered once and `before` counted only when `after` crosses something.
  bool replacement_adds(const Mesh& mesh, std::span<const VertexId> seeds, std::span<const FaceId> replaced,
                        std::span<const LocalFace> before, std::span<const LocalFace> after);

  /// Whether vertex v at `to` would leave more intersecting pairs around it than at `from` (its faces, with
  /// every other corner where the mesh has it, against each other and the faces within the rings): the
  /// check of a single vertex move, made before it (from = where v is) or after it (to = where v is).
  bool move_adds(const Mesh& mesh, VertexId v, const Vec3& from, const Vec3& to);

  /// The faces of `faces` as they are now.
  static std::vector<LocalFace> faces_now(const Mesh& mesh, std::span<const FaceId> faces);

  /// The faces with a corner in `vertices`, each once, in the order met.
  static std::vector<FaceId> faces_at(const Mesh& mesh, std::span<const VertexId> vertices);

 private:
  void gather(const Mesh& mesh, std::span<const VertexId> seeds);
  /// The gathered faces other than `replaced`, as they are now.
  std::vector<LocalFace> others(const Mesh& mesh, std::span<const FaceId> replaced) const;

  int rings_;
  MarkedVertexSet vertex_marks_;
  MarkedFaceSet face_marks_;
  std::vector<VertexId> vertices_;
  std::vector<FaceId> faces_;
};

/// Puts back the moved corners of the face pairs that intersect now but did not where the vertices were:
/// vertex v moved from before[v] (one position per vertex slot; the topology is unchanged since). Counts
/// the whole mesh's pairs (find_self_intersections), so it sees crossings however far from a move in rings
/// (where a crease folds the surface back, a move crosses faces many rings away), and repeats the count
/// until no new pair is left (each repetition puts at least one vertex back, so it ends). Returns the
/// number of vertices put back (0 without a count when no vertex moved). Deterministic; the counts are parallel.
std::size_t revert_new_crossings(Mesh& mesh, std::span<const Vec3> before);

/// The vertices that moved (position other than before[v]) among the corners of the pairs of `pairs` that
/// the positions in `before` did not have (is_listed_pair), ascending, each once: the moves to put back
/// for those pairs.
std::vector<std::uint32_t> moved_corners_of_new_pairs(const Mesh& mesh, std::span<const Vec3> before,
                                                      std::span<const FacePair> pairs);

}  // namespace evenmesh
