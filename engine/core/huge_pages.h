#pragma once
// Transparent huge pages for large fresh arrays.

#include <cstddef>

namespace evenmesh {

/// Asks the kernel to back the whole 2 MB pages inside [data, data + bytes) with transparent huge pages
/// (madvise MADV_HUGEPAGE; a no-op for ranges under 4 MB, where THP is off, or off Linux). Where the system
/// leaves THP to madvise (a common default), a fresh array of tens of MB otherwise takes one page fault per
/// 4 KB on first touch: with large blocks mapped on their own (the CLI's memory mode) those faults are a
/// large part of a large run's system time (bench/README.md, "Large models").
void advise_huge_pages(const void* data, std::size_t bytes) noexcept;

}  // namespace evenmesh
