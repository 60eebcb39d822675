#include "engine/schedule/cells.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

namespace evenmesh {

CellSchedule schedule_by_cells(std::span<const Vec3> positions, std::span<const std::uint32_t> items, double radius) {
  EVENMESH_CHECK(radius > 0 && std::isfinite(radius), "schedule_by_cells: the radius must be positive and finite");
  // A cell a little wider than the radius, so that rounding in the division cannot bring two points of
  // cells two apart within it.
  const double width = 1.01 * radius;
  // One 64-bit word per item, sorted: the class (3 bits) and the cell (29 bits: 10, 10 and 9 per axis,
  // where coordinates further apart alias, which only merges far cells into one task) above the id.
  std::vector<std::uint64_t> keyed(items.size());
  parallel_for(std::size_t(0), items.size(), [&](std::size_t i) {
    const Vec3& p = positions[items[i]];
    std::uint64_t cell = 0, parity = 0;
    constexpr int kBits[3] = {10, 10, 9};
    for (int axis = 0, shift = 0; axis < 3; shift += kBits[axis], ++axis) {
      // Clamped: a coordinate very far out in cells would not convert (its cell only aliases another).
      const auto c = std::uint64_t(std::int64_t(std::clamp(std::floor(p[axis] / width), -0x1p62, 0x1p62)));
      parity |= (c & 1) << axis;
      cell |= (c & ((std::uint64_t(1) << kBits[axis]) - 1)) << shift;
    }
    keyed[i] = (parity << 29 | cell) << 32 | items[i];
  });
  // Keys and ids together are distinct, so the sorted order is the same whatever the sort's schedule.
  tbb::parallel_sort(keyed.begin(), keyed.end());
  CellSchedule out;
  out.items.resize(keyed.size());
  out.cell_offsets.push_back(0);
  out.class_offsets.assign(9, 0);
  const auto cell_of = [&](std::size_t i) { return keyed[i] >> 32; };
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    out.items[i] = std::uint32_t(keyed[i]);
    if (i > 0 && cell_of(i) != cell_of(i - 1)) out.cell_offsets.push_back(std::uint32_t(i));
  }
  out.cell_offsets.push_back(std::uint32_t(keyed.size()));
  if (keyed.empty()) out.cell_offsets.pop_back();
  // Cells per class, then the running sum.
  for (std::uint32_t k = 0; k + 1 < out.cell_offsets.size(); ++k)
    ++out.class_offsets[(cell_of(out.cell_offsets[k]) >> 29) + 1];
  for (int c = 0; c < 8; ++c) out.class_offsets[std::size_t(c) + 1] += out.class_offsets[std::size_t(c)];
  return out;
}

}  // namespace evenmesh
