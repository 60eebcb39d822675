#pragma once
// Untangling (not in the paper): the last stage of a remesh, which removes the self-intersections the earlier
// stages left (faces that cut through a nearby sheet of a thin part, folds at tight bends) without giving up
// the interval. Design: docs/method.md, "Fidelity to the input" ("Self-intersections").

#include "engine/geometry/self_intersection.h"
#include "engine/mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace evenmesh {

class ReferenceSurface;  // engine/remesh/projection.h (which includes options.h, which includes this header)

struct UntangleOptions {
  bool enabled = true;
  int max_rounds = 8;
};

struct UntangleStats {
  std::uint64_t before = 0, after = 0;  ///< self-intersections (CGAL's count) before and after the stage
  int rounds = 0;
  std::size_t moves = 0, flips = 0, collapses = 0;
};

/// Untangles `mesh` on `reference` (normally the input surface). Each round finds every intersecting face
/// pair (find_self_intersections) and visits the vertices of those faces in ascending id order, trying for
/// each a move (in its tangent plane or towards its neighbours, or along its curve, projected back onto the
/// reference), a flip of the
/// edges of its faces, and a collapse into a neighbour that stays where it is. A change is kept only if it
/// lowers the number of intersections its new faces have with the rest of the mesh and with each other,
/// folds no face, and leaves no more of its edges outside [emin, emax] than before. A vertex whose
/// neighbourhood changed in the round waits for the next one (the round's index of the mesh is built at
/// its start). Rounds stop when no pair is left, a round changes nothing, or after options.max_rounds.
/// Locked vertices do not move; curve vertices move along their curve, except that a crease vertex (a
/// feature curve's, off the boundary) whose curve moves all fail tries the interior vertex's moves, onto the
/// surface; neither is collapsed away;
/// the mesh may hold deleted elements afterwards (the caller compacts). Serial and deterministic; only each
/// round's global count is parallel.
/// `pairs_now` (optional): the mesh's intersecting pairs as find_self_intersections() lists them, when the
/// caller has them (the fit's guard), so that the stage does not count them again.
UntangleStats untangle(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                       const UntangleOptions& options = {}, const std::vector<FacePair>* pairs_now = nullptr);

}  // namespace evenmesh
