#include "core/math/magnitude_quantile.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace corrode {

namespace {

// A magnitude's bits order like its value: with the sign cleared a float's bits are an unsigned
// integer that grows with it (-0 and +0 alike are 0, NaN above +inf).
std::uint32_t magnitude_bits(float x) { return std::bit_cast<std::uint32_t>(x) & 0x7fffffffu; }

// Shorter rows are selected on a copy, where the passes' setup outweighs the copy (20 000
// spread values: 19 against 50 us; 50 000: 245 against 80 us).
constexpr std::size_t kCountingFrom = std::size_t{1} << 15;
constexpr std::size_t kGrain = std::size_t{1} << 15;

// The 31 bits are found in three counting passes, top bits first; a thread's 2048 counts stay in
// the first-level cache.
constexpr int kPassBits[] = {11, 10, 10};
constexpr std::size_t kMaxBins = std::size_t{1} << std::ranges::max(kPassBits);
using Counts = std::array<std::uint32_t, kMaxBins>;

float select_on_copy(std::span<const float> values, std::size_t k) {
  std::vector<std::uint32_t> bits(values.size());
  std::transform(values.begin(), values.end(), bits.begin(), magnitude_bits);
  std::nth_element(bits.begin(), bits.begin() + static_cast<std::ptrdiff_t>(k), bits.end());
  return std::bit_cast<float>(bits[k]);
}

}  // namespace

float kth_smallest_magnitude(std::span<const float> values, std::size_t k) {
  if (k >= values.size()) throw std::out_of_range("kth_smallest_magnitude: k is past the row's end");
  if (values.size() < kCountingFrom) return select_on_copy(values, k);
  const tbb::blocked_range<std::size_t> all(0, values.size(), kGrain);
  // Each pass counts, among the magnitudes whose top bits are the k-th's found so far, how many
  // have each value of the next bits; the k-th's next bits are where the running count passes
  // k. Integer sums: the same whatever the threads.
  std::uint32_t prefix = 0;  // the k-th magnitude's top `known` bits
  int known = 0;
  std::size_t below = 0;  // magnitudes below every one with that prefix
  for (const int width : kPassBits) {
    const int shift = 31 - known - width;
    const std::uint32_t mask = (std::uint32_t{1} << width) - 1;
    tbb::enumerable_thread_specific<Counts> per_thread([] { return Counts{}; });
    tbb::parallel_for(all, [&](const tbb::blocked_range<std::size_t>& r) {
      Counts& counts = per_thread.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const std::uint32_t bits = magnitude_bits(values[i]);
        if (bits >> (shift + width) == prefix) ++counts[(bits >> shift) & mask];
      }
    });
    std::uint32_t bin = 0;
    for (;; ++bin) {
      std::size_t in_bin = 0;
      for (const Counts& c : per_thread) in_bin += c[bin];
      if (below + in_bin > k) break;
      below += in_bin;
    }
    prefix = (prefix << width) | bin;
    known += width;
  }
  return std::bit_cast<float>(prefix);
}

}  // namespace corrode
