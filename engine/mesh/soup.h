#pragma once
// Indexed face sets as they come out of files, before any topology is built.

#include "engine/core/types.h"

#include <array>
#include <cstdint>
#include <span>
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

/// A read-only view of an indexed triangle soup held elsewhere: a TriangleSoup, or a caller's own arrays
/// (the Python module's numpy buffers), which analysis and building then read without a copy. The same
/// contract as TriangleSoup: indices in range, faces possibly degenerate or non-manifold.
struct SoupView {
  std::span<const Vec3> positions;
  std::span<const Triangle> triangles;

  SoupView() = default;
  SoupView(std::span<const Vec3> p, std::span<const Triangle> t) : positions(p), triangles(t) {}
  SoupView(const TriangleSoup& soup) : positions(soup.positions), triangles(soup.triangles) {}  // NOLINT: implicit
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
