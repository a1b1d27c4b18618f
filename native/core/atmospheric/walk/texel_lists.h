// The walk's two lists of corroded texels -- the frontier (with a clean neighbour) and the
// interior (without) -- in one buffer of a slot per texel: a texel is on one list at most, so the
// frontier grows up from the start and the interior down from the end, and the two never need
// more than the texel count together (no growth, no copies, one allocation).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/util/large_buffer.h"
#include "core/util/release_storage.h"

namespace corrode {

class TexelLists {
 public:
  enum Which : std::uint8_t { kFrontier = 0, kInterior = 1 };

  explicit TexelLists(std::size_t texels) : slots_(texels) {}

  std::size_t size(Which list) const { return size_[list]; }
  bool empty(Which list) const { return size_[list] == 0; }
  std::uint32_t at(Which list, std::size_t slot) const { return slots_[position(list, slot)]; }
  void set(Which list, std::size_t slot, std::uint32_t texel) { slots_[position(list, slot)] = texel; }
  // Appends texel; returns its slot.
  std::uint32_t push_back(Which list, std::uint32_t texel) {
    const std::size_t slot = size_[list]++;
    set(list, slot, texel);
    return static_cast<std::uint32_t>(slot);
  }
  std::uint32_t back(Which list) const { return at(list, size_[list] - 1); }
  void pop_back(Which list) { --size_[list]; }
  // Gives the buffer back (the lists are empty afterwards and must not be used again).
  void release() {
    // Swapped with an empty one to free the storage (= {} would only clear it).
    release_storage(slots_);
    size_[0] = size_[1] = 0;
  }

 private:
  std::size_t position(Which list, std::size_t slot) const { return list == kFrontier ? slot : slots_.size() - 1 - slot; }

  LargeVector<std::uint32_t> slots_;
  std::size_t size_[2] = {0, 0};
};

}  // namespace corrode
