// The neighbours of one texel as a small value: at most kMaxNeighbours of them (8 around in UV,
// the rest across seams), kept on the stack.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace corrode {

// A texel has at most 8 UV neighbours; seams add a few (a texel can face two across a corner).
inline constexpr std::size_t kMaxNeighbours = 24;

class NeighbourList {
 public:
  void push_back(std::uint32_t texel) { texels_[size_++] = texel; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const std::uint32_t* begin() const { return texels_.data(); }
  const std::uint32_t* end() const { return texels_.data() + size_; }
  std::uint32_t operator[](std::size_t k) const { return texels_[k]; }

 private:
  std::array<std::uint32_t, kMaxNeighbours> texels_;
  std::size_t size_ = 0;
};

}  // namespace corrode
