#pragma once
// A std::vector whose resize() and size constructor leave new elements uninitialised (default-initialised),
// for the large arrays the engine fills in parallel right after growing them.
// Design: docs/architecture.md, "Arrays filled in parallel".

#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/core/parallel.h"

namespace evenmesh {

/// Allocator adaptor that default-initialises on construct() without arguments (a no-op for trivial types
/// and for Eigen's fixed-size vectors); every other construct() is forwarded.
template <class T, class Base = std::allocator<T>>
class DefaultInitAllocator : public Base {
  using Traits = std::allocator_traits<Base>;

 public:
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U, typename Traits::template rebind_alloc<U>>;
  };
  using Base::Base;
  DefaultInitAllocator() = default;
  template <class U, class B>
  DefaultInitAllocator(const DefaultInitAllocator<U, B>& other) noexcept : Base(static_cast<const B&>(other)) {}

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    Traits::construct(static_cast<Base&>(*this), p, std::forward<Args>(args)...);
  }
};

template <class T>
using PodVector = std::vector<T, DefaultInitAllocator<T>>;

/// Sizes v to `size` elements, new ones set to `value`; when the capacity must grow it grows to size + size/8
/// (std::vector's doubling would leave up to half of a large mesh's arrays unused) and the old elements are
/// copied in parallel, as the new ones are filled.
template <class T>
void grow_parallel(PodVector<T>& v, std::size_t size, const T& value) {
  constexpr std::size_t kGrain = 1 << 14;
  const std::size_t old = v.size();
  if (size <= old) {
    v.resize(size);
    return;
  }
  if (v.capacity() < size) {
    PodVector<T> grown;
    grown.reserve(size + size / 8);
    grown.resize(old);
    parallel_for_chunks(
        std::size_t(0), old,
        [&](std::size_t b, std::size_t e) {
          std::copy(v.begin() + std::ptrdiff_t(b), v.begin() + std::ptrdiff_t(e), grown.begin() + std::ptrdiff_t(b));
        },
        kGrain);
    v.swap(grown);
  }
  v.resize(size);
  parallel_for_chunks(
      old, size,
      [&](std::size_t b, std::size_t e) {
        std::fill(v.begin() + std::ptrdiff_t(b), v.begin() + std::ptrdiff_t(e), value);
      },
      kGrain);
}

}  // namespace evenmesh
