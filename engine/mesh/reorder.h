#pragma once
// Spatial reordering of a mesh's elements for memory locality.
//
// Operations append new vertices and faces at the end of the arrays, so after a few remeshing iterations
// neighbours in the mesh are far apart in memory and every ring walk misses the cache. Reordering the
// vertices along a Morton (Z-order) curve of their positions, and the faces by their first vertex, restores
// locality (geogram and meshoptimizer do the same).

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
