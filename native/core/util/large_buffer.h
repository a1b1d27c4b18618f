// Large buffers (maps, mesh arrays, per-vertex rows): allocated without zero-filling and, from
// 256 KiB, straight from the kernel on transparent huge pages. A stage that makes such a buffer
// writes every element of it in parallel, so its pages are first touched by the threads that use
// them instead of by a serial memset; with 2 MiB pages a 64 MiB plane takes some 32 page faults
// instead of 16000. On a virtual machine a fresh 4 KiB page costs some 8 us to touch, so a 2 MB
// row of one float per vertex of a 1M-triangle mesh took 4 ms before its first value, against
// 0.07 ms on one huge page; glibc hands blocks that large out afresh from the kernel on nearly
// every allocation, so the heap's pages are no warmer. A block between 256 KiB and 2 MiB takes a
// whole huge page.
//
// The kernel zeroes every page it hands out, and on a virtual machine that first touch is the
// dearest part of a fresh page. A ReuseScope keeps the large blocks given back while it lives and
// hands them out again for requests of the same rounded size, so a bake whose maps come and go
// (the layer planes, then the PBR planes) pays for its pages once. Reused blocks hold whatever
// was written before: the allocator's contract is "uninitialised" either way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace corrode {

namespace large_buffer {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kThreshold = std::size_t{256} << 10;  // below this, the heap serves better

inline std::size_t rounded(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// Blocks given back while a ReuseScope lives, process-wide (several scopes may nest or overlap
// on different threads; the blocks go back to the kernel when the last one ends).
struct KeptBlocks {
  std::mutex mutex;
  int scopes = 0;
  std::vector<std::pair<std::size_t, void*>> blocks;  // (rounded size, block)
};
inline KeptBlocks& kept_blocks() {
  static KeptBlocks kept;
  return kept;
}

inline void release(void* p, std::size_t size) {
#if defined(__linux__)
  ::munmap(p, size);
#else
  (void)p;
  (void)size;
#endif
}

// Anonymous memory aligned to a huge page, advised to use huge pages (Linux: honoured when
// transparent_hugepage is "madvise" or "always"); nullptr when the system refuses.
inline void* map(std::size_t bytes) {
#if defined(__linux__)
  const std::size_t size = rounded(bytes);
  {
    KeptBlocks& kept = kept_blocks();
    const std::lock_guard<std::mutex> lock(kept.mutex);
    for (std::size_t k = kept.blocks.size(); k-- > 0;)
      if (kept.blocks[k].first == size) {
        void* block = kept.blocks[k].second;
        kept.blocks.erase(kept.blocks.begin() + static_cast<std::ptrdiff_t>(k));
        return block;
      }
  }
  void* raw = ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  auto* start = static_cast<char*>(raw);
  auto* aligned = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(start) + kHugePage - 1) / kHugePage * kHugePage);
  if (aligned > start) ::munmap(start, static_cast<std::size_t>(aligned - start));
  char* end = aligned + size;
  if (start + size + kHugePage > end) ::munmap(end, static_cast<std::size_t>(start + size + kHugePage - end));
  ::madvise(aligned, size, MADV_HUGEPAGE);
  return aligned;
#else
  (void)bytes;
  return nullptr;
#endif
}

// Advises huge pages for the whole 2 MiB pages within [p, p + bytes) of a block not yet
// touched: a std::vector the heap has just reserved. glibc maps blocks above its mmap threshold
// (at most 32 MiB) afresh on each allocation, so a 4M-triangle mesh's positions would otherwise
// fault in 12000 small pages each time it is read in, while a 1M one reuses warm heap memory.
inline void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < kThreshold) return;
  const auto first = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (first + kHugePage - 1) / kHugePage * kHugePage;
  const std::uintptr_t end = (first + bytes) / kHugePage * kHugePage;
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

inline void unmap(void* p, std::size_t bytes) {
  const std::size_t size = rounded(bytes);
  {
    KeptBlocks& kept = kept_blocks();
    const std::lock_guard<std::mutex> lock(kept.mutex);
    if (kept.scopes > 0) {
      try {
        kept.blocks.emplace_back(size, p);
        return;
      } catch (const std::bad_alloc&) {
        // no room to remember it: give it back
      }
    }
  }
  release(p, size);
}

// While one lives, large blocks given back are kept for reuse (see the top of this file).
class ReuseScope {
 public:
  ReuseScope() {
    KeptBlocks& kept = kept_blocks();
    const std::lock_guard<std::mutex> lock(kept.mutex);
    ++kept.scopes;
  }
  ~ReuseScope() {
    std::vector<std::pair<std::size_t, void*>> blocks;
    {
      KeptBlocks& kept = kept_blocks();
      const std::lock_guard<std::mutex> lock(kept.mutex);
      if (--kept.scopes > 0) return;
      blocks.swap(kept.blocks);
    }
    for (const auto& [size, block] : blocks) release(block, size);
  }
  ReuseScope(const ReuseScope&) = delete;
  ReuseScope& operator=(const ReuseScope&) = delete;
};

// Blocks kept for reuse right now (for tests).
inline std::size_t kept_block_count() {
  KeptBlocks& kept = kept_blocks();
  const std::lock_guard<std::mutex> lock(kept.mutex);
  return kept.blocks.size();
}

}  // namespace large_buffer

// std::allocator's interface; blocks of kThreshold bytes or more from large_buffer::map (on Linux;
// the size alone tells deallocate which path a block came from), smaller ones from the heap.
// resize() default-initializes (leaves floats as they are) instead of writing zeros.
template <class T>
struct UninitializedAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= large_buffer::kThreshold) {
      if (void* p = large_buffer::map(bytes)) return static_cast<T*>(p);
      throw std::bad_alloc();
    }
#endif
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= large_buffer::kThreshold) return large_buffer::unmap(p, bytes);
#endif
    std::allocator<T>().deallocate(p, n);
  }

  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const UninitializedAllocator<U>&) const noexcept {
    return true;
  }
};

// A vector of T that resize() leaves uninitialised, large ones on huge pages.
template <class T>
using LargeVector = std::vector<T, UninitializedAllocator<T>>;

}  // namespace corrode
