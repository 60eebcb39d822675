#pragma once
// Corners of a mesh's boundary: the vertices where a boundary loop turns sharply, which the remesher keeps
// where they are (locked) so that a square stays a square and a notch of a scan's hole keeps its tip.

#include "engine/mesh/mesh.h"

#include <vector>

namespace evenmesh {

/// The boundary vertices whose loop turns by more than min_turn_deg (the angle between the incoming and the
/// outgoing boundary edge), strongest turn first, skipping any closer than `spacing` along its loop to one
/// already taken (so that the boundary between two corners always has room for an edge of the interval).
/// Ascending ids. A loop shorter than 3·spacing gets none.
std::vector<VertexId> boundary_corners(const Mesh& mesh, double min_turn_deg, double spacing);

}  // namespace evenmesh
