#pragma once
// Untangling: the last stage of a remesh, which removes the self-intersections the earlier stages left
// (faces that cut through a nearby sheet of a thin part, folds at tight bends) without giving up the interval.
//
// Each round finds every intersecting face pair of the mesh (find_self_intersections), then visits the
// vertices of those faces in ascending id order and tries, for each, (1) moving it: towards the centroid of
// its neighbours in its tangent plane (full, half and quarter step) or a quarter or half of emin in eight
// directions of that plane, projected back onto the reference surface, or, for a boundary or feature vertex
// that is not a corner, along its curve, projected onto the reference's curves (the candidate with the
// fewest intersections wins), (2) flipping the edges of its faces, and (3) collapsing it into a neighbour,
// which stays where it is (the mesh may hold deleted elements afterwards). A change is kept only if it lowers the
// number of intersections its new faces have with the rest of the mesh and with each other, folds no face, and leaves
// no more of its edges outside [emin, emax] than before. A vertex whose neighbourhood changed in the round
// waits for the next one (the round's index of the mesh is built at its start). Rounds stop when no pair is
// left, a round changes nothing, or after max_rounds.
//
// Serial and deterministic (there are few such faces); the global count of each round is parallel.

#include "engine/mesh/mesh.h"

#include <cstdint>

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

/// Untangles `mesh` on `reference` (normally the input surface). Locked vertices do not move, curve vertices
/// move only along their curve, and neither is collapsed away; the caller compacts afterwards.
UntangleStats untangle(Mesh& mesh, const ReferenceSurface& reference, double emin, double emax,
                       const UntangleOptions& options = {});

}  // namespace evenmesh
