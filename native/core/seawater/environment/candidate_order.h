// The visiting order of the surface graph's sampling candidates (surface_graph.h): ascending
// (key, index), the order of sorting them all, without holding them all. The 64-bit keys are
// split into 2^b even ranges by their top bits; each range's candidates are made (every key is
// derived again) and sorted in turn, so a range of about `slice` candidates is all that is held.
// b is at most kMaxCandidateRangeBits: past that, a huge candidate set takes more memory rather
// than more passes over all the keys.
#pragma once

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace corrode {

struct SampleCandidate {
  std::uint64_t key;
  std::uint32_t index, triangle;
  bool operator<(const SampleCandidate& o) const { return key != o.key ? key < o.key : index < o.index; }
};

inline constexpr std::size_t kCandidateSlice = std::size_t{1} << 16;  // 1 MB of candidates
inline constexpr int kMaxCandidateRangeBits = 4;

// Calls visit(candidate) for every candidate k in [0, offset.back()), triangle t holding
// [offset[t], offset[t + 1]) (offset ascending, offset[0] == 0), key(k) its key, in ascending
// (key, index) order. key must be a pure function (it is called from several threads).
template <class Key, class Visit>
void visit_candidates_in_key_order(std::span<const std::size_t> offset, const Key& key, Visit&& visit,
                                   std::size_t slice = kCandidateSlice) {
  if (offset.size() < 2) return;
  const std::size_t count = offset.back();
  int bits = 0;
  while (bits < kMaxCandidateRangeBits && (count >> bits) > slice) ++bits;
  const auto range_of = [bits](std::uint64_t k) { return bits == 0 ? std::uint64_t{0} : k >> (64 - bits); };

  // Candidates are counted and placed per fixed chunk of indices, so the parallel fill is
  // deterministic.
  constexpr std::size_t kChunk = 4096;
  const std::size_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<std::size_t> chunk_start(chunks + 1, 0);
  std::vector<SampleCandidate> range;
  for (std::uint64_t r = 0; r < (std::uint64_t{1} << bits); ++r) {
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      std::size_t n = 0;
      for (std::size_t k = c * kChunk; k < std::min(count, (c + 1) * kChunk); ++k) n += range_of(key(k)) == r;
      chunk_start[c + 1] = n;
    });
    for (std::size_t c = 0; c < chunks; ++c) chunk_start[c + 1] += chunk_start[c];
    range.resize(chunk_start[chunks]);
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      const std::size_t first = c * kChunk, last = std::min(count, (c + 1) * kChunk);
      // The triangle of `first`: the last t with offset[t] <= first (empty triangles skipped).
      auto t = static_cast<std::size_t>(std::upper_bound(offset.begin(), offset.end(), first) - offset.begin()) - 1;
      std::size_t at = chunk_start[c];
      for (std::size_t k = first; k < last; ++k) {
        while (offset[t + 1] <= k) ++t;
        const std::uint64_t k_key = key(k);
        if (range_of(k_key) == r)
          range[at++] = {k_key, static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(t)};
      }
    });
    std::sort(range.begin(), range.end());
    for (const SampleCandidate& candidate : range) visit(candidate);
  }
}

}  // namespace corrode
