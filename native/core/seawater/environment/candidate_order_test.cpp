// visit_candidates_in_key_order: the same sequence as sorting every candidate by (key, index),
// however many key ranges it takes, with each candidate on its own triangle.
#include "core/seawater/environment/candidate_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/util/random.h"

namespace corrode {
namespace {

// Triangle starts with some empty triangles (a zero count) among them.
std::vector<std::size_t> offsets(std::size_t triangles) {
  std::vector<std::size_t> offset(triangles + 1, 0);
  for (std::size_t t = 0; t < triangles; ++t) offset[t + 1] = offset[t] + hash_combine(7, 1, t) % 5;
  return offset;
}

std::vector<SampleCandidate> sorted_all(const std::vector<std::size_t>& offset, auto key) {
  std::vector<SampleCandidate> all;
  for (std::size_t t = 0; t + 1 < offset.size(); ++t)
    for (std::size_t k = offset[t]; k < offset[t + 1]; ++k)
      all.push_back({key(k), static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(t)});
  std::sort(all.begin(), all.end());
  return all;
}

std::vector<SampleCandidate> visited(const std::vector<std::size_t>& offset, auto key, std::size_t slice) {
  std::vector<SampleCandidate> out;
  visit_candidates_in_key_order(offset, key, [&](const SampleCandidate& c) { out.push_back(c); }, slice);
  return out;
}

void expect_same(const std::vector<SampleCandidate>& a, const std::vector<SampleCandidate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key) << i;
    EXPECT_EQ(a[i].index, b[i].index) << i;
    EXPECT_EQ(a[i].triangle, b[i].triangle) << i;
  }
}

TEST(CandidateOrder, MatchesAFullSortInOneOrManyRanges) {
  const auto offset = offsets(5000);  // about 10000 candidates, over several 4096-index chunks
  const auto key = [](std::size_t k) { return hash_combine(3, 9, k); };
  const auto expected = sorted_all(offset, key);
  ASSERT_GT(expected.size(), 8000u);
  for (std::size_t slice : {std::size_t{1} << 20, std::size_t{3000}, std::size_t{1}})
    expect_same(visited(offset, key, slice), expected);
}

TEST(CandidateOrder, BreaksEqualKeysByIndex) {
  const auto offset = offsets(3000);
  // Few distinct keys, spread over the whole range so that they fall into different ranges.
  const auto key = [](std::size_t k) { return hash_combine(5, 2, k % 17); };
  expect_same(visited(offset, key, 100), sorted_all(offset, key));
}

TEST(CandidateOrder, VisitsNothingWithoutCandidates) {
  const auto key = [](std::size_t k) { return k; };
  EXPECT_TRUE(visited({0, 0, 0}, key, 4).empty());
  EXPECT_TRUE(visited({}, key, 4).empty());
}

}  // namespace
}  // namespace corrode
