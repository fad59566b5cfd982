// Vectors for whole voxel grids.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace voxshell {

// std::allocator, except that resize() leaves new elements uninitialised: grids of tens of millions of voxels
// are filled (in parallel) right after they are sized, and a serial zero-fill first would only cost time.
// Whoever resizes writes every element. Grids of 4 MiB or more are 2 MiB-aligned and offered to the kernel as
// transparent huge pages (Linux): touching a fresh 48 MB grid then takes 24 page faults instead of 12,000,
// which is most of the cost of its first fill.
template <class T>
struct UninitAllocator : std::allocator<T> {
  static constexpr size_t kHuge = size_t(2) << 20;
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < 2 * kHuge) return std::allocator<T>::allocate(n);
    const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without it, the pages are ordinary
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) noexcept {
    if (n * sizeof(T) < 2 * kHuge) return std::allocator<T>::deallocate(p, n);
    std::free(p);
  }
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  UninitAllocator() = default;
  template <class U>
  UninitAllocator(const UninitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
template <class T>
using GridVector = std::vector<T, UninitAllocator<T>>;

}  // namespace voxshell
