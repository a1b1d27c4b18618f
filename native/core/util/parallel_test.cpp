#include "core/util/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <utility>
#include <vector>

#include "core/util/errors.h"

namespace corrode {
namespace {

TEST(ParallelRangesReporting, CoversEveryIndexOnceInDisjointRanges) {
  for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{100000}}) {
    std::vector<std::atomic<int>> visits(count);
    std::mutex mutex;
    std::vector<std::pair<std::size_t, std::size_t>> ranges;
    std::vector<double> reported;
    Progress progress([&](double fraction, std::string_view) {
      reported.push_back(fraction);
      return true;
    });
    parallel_ranges_reporting(
        count, Progress::Span(progress, 0, 1, "ranges"),
        [&](std::size_t begin, std::size_t end) {
          {
            const std::lock_guard<std::mutex> lock(mutex);
            ranges.emplace_back(begin, end);
          }
          for (std::size_t i = begin; i != end; ++i) ++visits[i];
        },
        8);
    for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(visits[i].load(), 1) << "index " << i;
    for (const auto& [begin, end] : ranges) EXPECT_LT(begin, end);
    // Progress from 0 to 1, never backwards, once per chunk (at most 8) besides the start.
    ASSERT_GE(reported.size(), 2u);
    EXPECT_EQ(reported.front(), 0.0);
    EXPECT_EQ(reported.back(), 1.0);
    for (std::size_t k = 1; k < reported.size(); ++k) EXPECT_LE(reported[k - 1], reported[k]);
    EXPECT_LE(reported.size(), 9u);
  }
}

TEST(ParallelRangesReporting, StopsBetweenChunksWhenCancelled) {
  std::atomic<std::size_t> done{0};
  int calls = 0;
  Progress progress([&](double, std::string_view) { return ++calls < 3; });  // stop at the 2nd chunk's end
  EXPECT_THROW(parallel_ranges_reporting(
                   1000, Progress::Span(progress, 0, 1, "ranges"),
                   [&](std::size_t begin, std::size_t end) { done += end - begin; }, 10),
               Cancelled);
  EXPECT_EQ(done.load(), 200u);  // two chunks of 100, the rest never started
}

}  // namespace
}  // namespace corrode
