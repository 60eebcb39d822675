#pragma once
// Bit spreading for 3-D Morton (Z-order) codes: code = spread(x) | spread(y) << 1 | spread(z) << 2. Used to
// order vertices (the mesh reorder), triangles (the BVH's clusters) and queries (batched BVH queries) so that
// neighbours in space are neighbours in memory.

#include <cstdint>

namespace evenmesh {

/// Spreads the low 21 bits of x so that two zero bits separate each (codes of up to 63 bits).
constexpr std::uint64_t morton_spread21(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Spreads the low 10 bits of x the same way (codes of up to 30 bits).
constexpr std::uint32_t morton_spread10(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

static_assert(morton_spread21(0x1fffff) == 0x1249249249249249ULL);
static_assert(morton_spread10(0x3ff) == 0x09249249u);

}  // namespace evenmesh
