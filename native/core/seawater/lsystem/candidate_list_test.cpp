// CandidateList: an owning array that behaves as a value (deep copies, equality by content) and
// keeps the module string's elements small.
#include "core/seawater/lsystem/candidate_list.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "core/seawater/lsystem/modules.h"

namespace corrode::lsystem {
namespace {

TEST(CandidateList, EmptyByDefaultAndFromAnEmptyVector) {
  const CandidateList none;
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.begin(), none.end());
  EXPECT_EQ(none, CandidateList(std::vector<VertexId>{}));
}

TEST(CandidateList, HoldsTheIdsInOrder) {
  const CandidateList list(std::vector<VertexId>{7, 3, 9});
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list.front(), 7u);
  EXPECT_EQ(list[1], 3u);
  EXPECT_EQ(std::vector<VertexId>(list.begin(), list.end()), (std::vector<VertexId>{7, 3, 9}));
  EXPECT_EQ(list, (CandidateList{7, 3, 9}));
  EXPECT_FALSE(list == (CandidateList{7, 3}));
  EXPECT_FALSE(list == (CandidateList{7, 3, 8}));
}

TEST(CandidateList, CopiesAreIndependentAndMovesEmptyTheSource) {
  CandidateList a{1, 2};
  CandidateList b = a;
  EXPECT_EQ(a, b);
  EXPECT_NE(a.begin(), b.begin());
  b = CandidateList{4};
  EXPECT_EQ(a, (CandidateList{1, 2}));
  const CandidateList& same = a;
  a = same;  // self-assignment keeps the content
  EXPECT_EQ(a, (CandidateList{1, 2}));
  CandidateList c = std::move(a);
  EXPECT_EQ(c, (CandidateList{1, 2}));
  EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty by design
}

TEST(CandidateList, KeepsAModuleAtThreeWords) {
  // The reason it exists: a query no larger than a bud, so a module of the string is 24 bytes.
  EXPECT_LE(sizeof(Query), 16u);
  EXPECT_LE(sizeof(Module), 24u);
}

}  // namespace
}  // namespace corrode::lsystem
