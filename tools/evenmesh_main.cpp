#include "engine/core/huge_pages.h"
#include "tools/cli/app.h"
#include "tools/cli/process_info.h"

#include <cstdlib>
#include <new>

// The executable's operator new: malloc, plus transparent huge pages for large blocks once a command has
// chosen the memory heap policy (process_info.h). Those blocks are then mapped fresh for each allocation,
// and without the advice every 4 KB of them costs a page fault on first touch (on the 4M-face igea about
// 20 s of system time, against about 6 s with it). Only this executable's allocations are affected; the
// library never replaces operator new.
void* operator new(std::size_t bytes) {
  void* p = std::malloc(bytes == 0 ? 1 : bytes);
  if (!p) throw std::bad_alloc();
  if (bytes >= evenmesh::cli::kHugePageAdviceBytes && evenmesh::cli::huge_pages_for_large_blocks())
    evenmesh::advise_huge_pages(p, bytes);
  return p;
}
void* operator new[](std::size_t bytes) { return ::operator new(bytes); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

int main(int argc, char** argv) {
  evenmesh::cli::heap_for_speed();  // see process_info.h; the remesh command switches for large inputs
  return evenmesh::cli::run_cli(argc, argv);
}
