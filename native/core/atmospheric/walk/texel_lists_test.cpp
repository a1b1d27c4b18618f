#include "core/atmospheric/walk/texel_lists.h"

#include <gtest/gtest.h>

#include <vector>

namespace corrode {
namespace {

TEST(TexelLists, BothListsShareOneBufferWithoutOverlap) {
  TexelLists lists(6);
  for (std::uint32_t k = 0; k < 3; ++k) EXPECT_EQ(lists.push_back(TexelLists::kFrontier, k), k);
  for (std::uint32_t k = 3; k < 6; ++k) EXPECT_EQ(lists.push_back(TexelLists::kInterior, k), k - 3);
  EXPECT_EQ(lists.size(TexelLists::kFrontier), 3u);
  EXPECT_EQ(lists.size(TexelLists::kInterior), 3u);
  for (std::uint32_t k = 0; k < 3; ++k) {
    EXPECT_EQ(lists.at(TexelLists::kFrontier, k), k);
    EXPECT_EQ(lists.at(TexelLists::kInterior, k), k + 3);
  }
  EXPECT_EQ(lists.back(TexelLists::kFrontier), 2u);
  EXPECT_EQ(lists.back(TexelLists::kInterior), 5u);
  lists.set(TexelLists::kInterior, 0, lists.back(TexelLists::kInterior));
  lists.pop_back(TexelLists::kInterior);
  EXPECT_EQ(lists.size(TexelLists::kInterior), 2u);
  EXPECT_EQ(lists.at(TexelLists::kInterior, 0), 5u);
  EXPECT_EQ(lists.at(TexelLists::kFrontier, 2), 2u);
  lists.pop_back(TexelLists::kFrontier);
  EXPECT_TRUE(lists.push_back(TexelLists::kInterior, 2) == 2u);
  EXPECT_EQ(lists.at(TexelLists::kInterior, 2), 2u);
  EXPECT_EQ(lists.size(TexelLists::kFrontier) + lists.size(TexelLists::kInterior), 5u);
}

}  // namespace
}  // namespace corrode
