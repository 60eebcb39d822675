#include "engine/core/huge_pages.h"
#include "tools/cli/app.h"
#include "tools/cli/process_info.h"

#include <cstddef>
#include <cstdlib>
#include <new>

// The executable's operator new: malloc, plus transparent huge pages for large blocks once a command has
// chosen the memory heap policy (process_info.h). Those blocks are then mapped fresh for each allocation,
// and without the advice every 4 KB of them costs a page fault on first touch (a large part of a large
// run's system time; bench/README.md, "Large models"). Only this executable's allocations are affected; the
// library never replaces operator new.
//
// Every form of operator new and delete is replaced, so that each block is freed by the allocator that made
// it (a sanitizer's own operator new would otherwise meet this free(): the nothrow form is what
// std::stable_sort's buffer uses). All of them allocate with malloc or posix_memalign and free with free.
namespace {
void* allocate(std::size_t bytes, std::size_t alignment) noexcept {
  if (bytes == 0) bytes = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(bytes);
  } else if (posix_memalign(&p, alignment, bytes) != 0) {
    p = nullptr;
  }
  if (p && bytes >= evenmesh::cli::kHugePageAdviceBytes && evenmesh::cli::huge_pages_for_large_blocks())
    evenmesh::advise_huge_pages(p, bytes);
  return p;
}
void* allocate_or_throw(std::size_t bytes, std::size_t alignment) {
  void* p = allocate(bytes, alignment);
  if (!p) throw std::bad_alloc();
  return p;
}
constexpr std::size_t kDefault = alignof(std::max_align_t);
}  // namespace

void* operator new(std::size_t bytes) { return allocate_or_throw(bytes, kDefault); }
void* operator new[](std::size_t bytes) { return allocate_or_throw(bytes, kDefault); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept { return allocate(bytes, kDefault); }
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept { return allocate(bytes, kDefault); }
void* operator new(std::size_t bytes, std::align_val_t a) { return allocate_or_throw(bytes, std::size_t(a)); }
void* operator new[](std::size_t bytes, std::align_val_t a) { return allocate_or_throw(bytes, std::size_t(a)); }
void* operator new(std::size_t bytes, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(bytes, std::size_t(a));
}
void* operator new[](std::size_t bytes, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(bytes, std::size_t(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

int main(int argc, char** argv) {
  evenmesh::cli::heap_for_speed();  // see process_info.h; the remesh command switches for large inputs
  return evenmesh::cli::run_cli(argc, argv);
}
