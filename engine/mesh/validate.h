#pragma once
// The invariant checker of the halfedge mesh. Tests call it after every operation; the remesher can call it
// between passes in debug runs.

#include "engine/mesh/mesh.h"

#include <string>
#include <vector>

namespace evenmesh {

struct ValidationReport {
  static constexpr std::size_t kMaxProblems = 20;
  std::vector<std::string> problems;  ///< the first kMaxProblems violations, in element order
  std::size_t num_problems = 0;       ///< all violations

  [[nodiscard]] bool ok() const { return num_problems == 0; }
  /// All recorded problems, one per line.
  [[nodiscard]] std::string to_string() const;
};

/// Checks every invariant of Mesh on the live elements: corner vertices live and distinct per face;
/// opposites symmetric, live, and joining the same two vertices in reverse; no edge stored twice;
/// vertex halfedges outgoing, live, and on the boundary for boundary vertices; every vertex a single
/// fan (rotation from halfedge(v) visits all of v's outgoing halfedges); no live face referencing a dead
/// vertex and no used vertex without a halfedge; edge flags equal on both halfedges; live counts equal to
/// the flags. O(V + F · valence).
ValidationReport validate(const Mesh& mesh);

}  // namespace evenmesh
