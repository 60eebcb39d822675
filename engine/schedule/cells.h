#pragma once
// A spatial schedule for point-local work: items (vertices) binned in a grid whose cells are wider than the
// reach of the work, run as 8 classes of cells by the parity of their coordinates. Two items in different
// cells of one class are more than a cell apart, so work on one that reads and writes only within `radius`
// of its own point never touches what work on the other does: the cells of a class run in parallel, the
// items of a cell one after the other. Design: docs/architecture.md, "Schedules".

#include "engine/core/types.h"

#include <cstdint>
#include <span>
#include <vector>

namespace evenmesh {

struct CellSchedule {
  std::vector<std::uint32_t> items;          ///< the item ids, by class, then cell, then ascending id
  std::vector<std::uint32_t> cell_offsets;   ///< cell k holds items[cell_offsets[k] .. cell_offsets[k + 1])
  std::vector<std::uint32_t> class_offsets;  ///< class c holds cells class_offsets[c] .. class_offsets[c + 1] - 1

  [[nodiscard]] std::uint32_t num_cells() const { return std::uint32_t(cell_offsets.size() - 1); }
  [[nodiscard]] std::span<const std::uint32_t> cell_items(std::uint32_t k) const {
    return std::span<const std::uint32_t>(items).subspan(cell_offsets[k], cell_offsets[k + 1] - cell_offsets[k]);
  }
};

/// Bins `items` (distinct ids into `positions`, whose points are finite) into cubic cells wider than
/// `radius` (> 0 and finite) and groups the cells into the 8 parity classes. Cells whose coordinates alias
/// (1,024 cells apart along x or y, 512 along z) share a task, which only serialises more. Parallel (a sort
/// of 8 bytes per item); the result depends only on the input, never on the thread count.
[[nodiscard]] CellSchedule schedule_by_cells(std::span<const Vec3> positions, std::span<const std::uint32_t> items,
                                             double radius);

}  // namespace evenmesh
