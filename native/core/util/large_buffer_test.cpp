#include "core/util/large_buffer.h"

#include <gtest/gtest.h>

#include <cstddef>

namespace corrode {
namespace {

constexpr std::size_t kLarge = (std::size_t{16} << 20) / sizeof(float);  // 16 MiB of floats

TEST(LargeBuffer, AReuseScopeHandsAGivenBackBlockOutAgainAndReleasesItAtTheEnd) {
  ASSERT_EQ(large_buffer::kept_block_count(), 0u);
  {
    const large_buffer::ReuseScope reuse;
    const float* first = nullptr;
    {
      LargeVector<float> plane(kLarge);
      plane[0] = 1.f;
      plane[kLarge - 1] = 2.f;
      first = plane.data();
    }
    EXPECT_EQ(large_buffer::kept_block_count(), 1u);
    LargeVector<float> again(kLarge);
    EXPECT_EQ(again.data(), first);  // the same pages, not fresh ones
    EXPECT_EQ(large_buffer::kept_block_count(), 0u);
    LargeVector<float> other(kLarge / 2);  // another size: fresh pages
    EXPECT_NE(other.data(), first);
  }
  EXPECT_EQ(large_buffer::kept_block_count(), 0u);  // the scope's end gave everything back
}

TEST(LargeBuffer, WithoutAScopeBlocksGoStraightBackAndSmallOnesNeverLeaveTheHeap) {
  { LargeVector<float> plane(kLarge); }
  EXPECT_EQ(large_buffer::kept_block_count(), 0u);
  const large_buffer::ReuseScope reuse;
  { LargeVector<float> small(1000); }
  EXPECT_EQ(large_buffer::kept_block_count(), 0u);
  {
    const large_buffer::ReuseScope nested;
    { LargeVector<double> plane(kLarge); }
  }
  EXPECT_EQ(large_buffer::kept_block_count(), 1u);  // the outer scope still lives
}

TEST(LargeBuffer, ResizeLeavesElementsUninitialisedButKeepsWhatWasWritten) {
  LargeVector<int> values;
  values.resize(kLarge);
  for (std::size_t i = 0; i < kLarge; i += 4096) values[i] = static_cast<int>(i);
  values.resize(kLarge + 1);  // grows: the old elements move
  for (std::size_t i = 0; i < kLarge; i += 4096) ASSERT_EQ(values[i], static_cast<int>(i));
}

}  // namespace
}  // namespace corrode
