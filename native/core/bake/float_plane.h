// FloatPlane: one map's values, width * height floats, allocated without zero-filling. The stage
// that makes a plane writes every texel of it in parallel, so its pages are first touched by the
// threads that use them instead of by a serial memset (at 4096^2 a plane is 64 MiB).
#pragma once

#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace corrode {

template <class T>
struct UninitializedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  // resize() default-initializes (leaves floats as they are) instead of writing zeros.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

using FloatPlane = std::vector<float, UninitializedAllocator<float>>;

}  // namespace corrode
