// Vectors for whole voxel grids.
#pragma once
#include <memory>
#include <utility>
#include <vector>

namespace voxshell {

// std::allocator, except that resize() leaves new elements uninitialised: grids of tens of millions of voxels
// are filled (in parallel) right after they are sized, and a serial zero-fill first would only cost time.
// Whoever resizes writes every element.
template <class T>
struct UninitAllocator : std::allocator<T> {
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
