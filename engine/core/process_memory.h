#pragma once
// The resident memory of the running process, for the memory budget of a run (RemeshOptions::max_memory_bytes).

#include <cstddef>

namespace evenmesh {

/// Bytes of this process now resident in physical memory (Linux: /proc/self/statm); 0 where the system does
/// not say. Costs one small read, a few microseconds: meant for stage boundaries, not inner loops.
[[nodiscard]] std::size_t resident_bytes();

}  // namespace evenmesh
