// MeshStorage: one block holding every array SurfaceMesh derives from its positions and
// triangles (areas, normals, rows), each a MeshArray view into it, written element by element by
// the pass that computes it. Nothing is zero-filled ahead of the passes (a std::vector's resize()
// would, and a Vec3's constructor zeroes it even in a LargeVector), and one block instead of a
// dozen arrays means one set of huge pages: on a virtual machine each 4 KiB page fault costs
// microseconds, which for a mesh of 100k triangles adds up to more than the arithmetic.
// The arrays never change once built, so copies of a mesh share the block.
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <type_traits>

namespace corrode {

template <class T>
class MeshArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "elements are written in place, never constructed or destroyed");

 public:
  MeshArray() = default;
  MeshArray(T* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t size() const { return size_; }
  T* data() const { return data_; }
  T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() const { return data_; }
  T* end() const { return data_ + size_; }
  std::span<const T> view() const { return {data_, size_}; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

class MeshStorage {
 public:
  // Room for arrays whose bytes_for() sum to `bytes`. From kHugeFrom on the block comes from
  // large_buffer::map (huge pages, first touched by the threads that fill the arrays).
  explicit MeshStorage(std::size_t bytes);
  ~MeshStorage();
  MeshStorage(const MeshStorage&) = delete;
  MeshStorage& operator=(const MeshStorage&) = delete;

  // Bytes an array of `count` T takes in the block (each array starts on a cache line).
  template <class T>
  static constexpr std::size_t bytes_for(std::size_t count) {
    return (count * sizeof(T) + kAlign - 1) / kAlign * kAlign;
  }
  // The next `count` elements of the block, uninitialised.
  template <class T>
  MeshArray<T> take(std::size_t count) {
    const std::size_t bytes = bytes_for<T>(count);
    if (bytes > bytes_ - used_) throw std::logic_error("MeshStorage: arrays beyond the block's size");
    T* data = reinterpret_cast<T*>(block_ + used_);
    used_ += bytes;
    return {data, count};
  }

  static constexpr std::size_t kAlign = 64;
  // Below this the heap serves: clearing a 2 MiB huge page costs more than the 4 KiB faults of a
  // block under 4 MiB (meshes under some 50k triangles), and freed heap blocks come back warm.
  static constexpr std::size_t kHugeFrom = std::size_t{4} << 20;

 private:
  std::byte* block_ = nullptr;
  std::size_t bytes_ = 0, used_ = 0;
  bool mapped_ = false;
};

}  // namespace corrode
