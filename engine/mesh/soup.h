#pragma once
// Indexed face sets as they come out of files, before any topology is built.

#include "engine/core/types.h"

#include <array>
#include <cstdint>
#include <vector>

namespace evenmesh {

using Triangle = std::array<std::uint32_t, 3>;
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "Triangle spans alias index buffers");

/// An indexed triangle soup: positions plus triangles as vertex-index triples. No topology, no checks:
/// indices are in range (readers guarantee it) but faces may be degenerate, duplicated or non-manifold.
struct TriangleSoup {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

/// An indexed polygon soup (for example a dual mesh): face f uses indices[offsets[f] .. offsets[f+1]).
/// offsets has one more entry than there are faces and starts at 0.
struct PolygonSoup {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> offsets{0};

  [[nodiscard]] std::size_t num_faces() const { return offsets.size() - 1; }
};

}  // namespace evenmesh
