#pragma once
// Spatial reordering of a mesh's elements along a Morton curve, for memory locality.
// Design: docs/architecture.md, "Spatial reordering".

#include "engine/mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace evenmesh {

/// Renumbers the live vertices in Morton order of their positions (ties by old index) and the live faces by
/// their smallest new vertex index (ties by old index), dropping deleted elements (so it also compacts).
/// Deterministic; parallel. Returns the old-to-new vertex map (kInvalidIndex for deleted vertices).
/// Invalidates all ids.
std::vector<std::uint32_t> reorder_morton(Mesh& mesh);

}  // namespace evenmesh
