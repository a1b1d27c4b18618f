#include "core/bake/exr_chunk.h"

#include <Imath/half.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace corrode {
namespace {

using Bytes = std::vector<unsigned char>;

Bytes random_bytes(std::size_t size, unsigned seed, int alphabet = 256) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> byte(0, alphabet - 1);
  Bytes out(size);
  for (unsigned char& b : out) b = static_cast<unsigned char>(byte(random));
  return out;
}

// What OpenEXR's readers do after inflating or run-length decoding (internal_zip.c
// reconstruct and interleave): a running sum less 128 a byte, then the halves woven back.
Bytes undo_split_and_predict(Bytes t) {
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = static_cast<unsigned char>(t[i - 1] + t[i] - 128);
  Bytes out(t.size());
  const std::size_t half = (t.size() + 1) / 2;
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = i % 2 == 0 ? t[i / 2] : t[half + i / 2];
  return out;
}

// The two steps one after the other, as OpenEXR writes them.
Bytes split_then_predict(const Bytes& in) {
  Bytes s;
  for (std::size_t i = 0; i < in.size(); i += 2) s.push_back(in[i]);
  for (std::size_t i = 1; i < in.size(); i += 2) s.push_back(in[i]);
  Bytes t = s;
  for (std::size_t i = 1; i < s.size(); ++i) t[i] = static_cast<unsigned char>(s[i] - s[i - 1] + 128);
  return t;
}

Bytes split_and_predict(const Bytes& in) {
  Bytes out(in.size());
  exr_split_and_predict(in.data(), in.size(), out.data());
  return out;
}

// OpenEXR's run-length decoder (internal_rle.c): a negative count is that many literal bytes,
// any other count c is c + 1 copies of the next byte.
Bytes run_length_decode(const Bytes& records) {
  Bytes out;
  for (std::size_t i = 0; i < records.size();) {
    const int count = static_cast<signed char>(records[i++]);
    if (count < 0) {
      const auto from = records.begin() + static_cast<std::ptrdiff_t>(i);
      out.insert(out.end(), from, from - count);
      i += static_cast<std::size_t>(-count);
    } else {
      out.insert(out.end(), static_cast<std::size_t>(count) + 1, records[i++]);
    }
  }
  return out;
}

// The record rules one byte at a time, as internal_rle.c applies them.
Bytes run_length_reference(const Bytes& in) {
  Bytes out;
  std::size_t start = 0;
  const auto run_at = [&](std::size_t p) { return p + 2 < in.size() && in[p] == in[p + 1] && in[p + 1] == in[p + 2]; };
  while (start < in.size()) {
    std::size_t run = 1;
    while (start + run < in.size() && run < 128 && in[start + run] == in[start]) ++run;
    if (run >= 3) {
      out.push_back(static_cast<unsigned char>(run - 1));
      out.push_back(in[start]);
      start += run;
      continue;
    }
    std::size_t end = start + run;
    while (end < in.size() && end - start < 127 && !run_at(end)) ++end;
    out.push_back(static_cast<unsigned char>(-static_cast<int>(end - start)));
    out.insert(out.end(), in.begin() + static_cast<std::ptrdiff_t>(start),
               in.begin() + static_cast<std::ptrdiff_t>(end));
    start = end;
  }
  return out;
}

Bytes run_length_encode(const Bytes& in) {
  Bytes out(exr_run_length_bound(in.size()));
  out.resize(exr_run_length_encode(in.data(), in.size(), out.data()));
  return out;
}

TEST(ExrChunk, SplitAndPredictIsWhatOpenExrUndoes) {
  for (std::size_t size : {0, 1, 2, 3, 4, 31, 32, 33, 34, 35, 36, 63, 64, 65, 66, 100, 1001, 4096}) {
    const Bytes in = random_bytes(size, static_cast<unsigned>(size));
    const Bytes out = split_and_predict(in);
    EXPECT_EQ(out, split_then_predict(in)) << size;
    EXPECT_EQ(undo_split_and_predict(out), in) << size;
  }
  // A constant plane predicts to 128 after its first byte.
  const Bytes flat(40, 7);
  const Bytes out = split_and_predict(flat);
  EXPECT_EQ(out[0], 7);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_EQ(out[i], 128) << i;
}

TEST(ExrChunk, RunLengthRecordsFollowOpenExrsRules) {
  const auto run = [](std::size_t n, unsigned char b) { return Bytes(n, b); };
  EXPECT_EQ(run_length_encode(run(3, 9)), (Bytes{2, 9}));
  EXPECT_EQ(run_length_encode(run(128, 9)), (Bytes{127, 9}));
  EXPECT_EQ(run_length_encode(run(129, 9)), (Bytes{127, 9, 0xff, 9}));
  EXPECT_EQ(run_length_encode(run(300, 9)), (Bytes{127, 9, 127, 9, 43, 9}));
  EXPECT_EQ(run_length_encode(run(1, 9)), (Bytes{0xff, 9}));
  EXPECT_EQ(run_length_encode(run(2, 9)), (Bytes{0xfe, 9, 9}));
  // A literal ends where three equal bytes begin; two equal bytes stay inside it.
  EXPECT_EQ(run_length_encode(Bytes{1, 2, 2, 3, 4, 4, 4}), (Bytes{0xfc, 1, 2, 2, 3, 2, 4}));
  EXPECT_EQ(run_length_encode(Bytes{5, 5, 6, 6, 6}), (Bytes{0xfe, 5, 5, 2, 6}));
}

TEST(ExrChunk, RunLengthDecodesBackAtEveryEdgeLength) {
  for (std::size_t n : {1, 2, 3, 127, 128, 129, 300}) {
    Bytes literal(n);
    for (std::size_t i = 0; i < n; ++i) literal[i] = static_cast<unsigned char>(i * 7 + i / 3);
    const Bytes runs(n, 0x80);
    Bytes mixed = literal;
    mixed.insert(mixed.end(), runs.begin(), runs.end());
    mixed.insert(mixed.end(), literal.begin(), literal.end());
    for (const Bytes& in : {literal, runs, mixed, random_bytes(n * 5, static_cast<unsigned>(n), 3)}) {
      const Bytes packed = run_length_encode(in);
      EXPECT_LE(packed.size(), exr_run_length_bound(in.size()));
      EXPECT_EQ(run_length_decode(packed), in) << n;
    }
  }
  // Literal records never pass 127 bytes, runs never 128.
  Bytes long_mix = random_bytes(3000, 1, 4);
  long_mix.insert(long_mix.end(), 1000, 3);
  const Bytes packed = run_length_encode(long_mix);
  for (std::size_t i = 0; i < packed.size();) {
    const int count = static_cast<signed char>(packed[i]);
    EXPECT_GE(count, -127);
    i += count < 0 ? 1 + static_cast<std::size_t>(-count) : 2;
  }
}

TEST(ExrChunk, RunLengthRecordsEqualTheRulesByteByByte) {
  // Few distinct bytes give runs of every length; the sizes cross the 16-byte scans' edges.
  for (int alphabet : {1, 2, 3, 5, 256})
    for (std::size_t size = 0; size < 300; size += alphabet == 2 ? 1 : 7) {
      Bytes in = random_bytes(size, static_cast<unsigned>(size * 31 + static_cast<std::size_t>(alphabet)), alphabet);
      if (alphabet == 256 && size > 40) std::fill(in.begin() + 20, in.begin() + 35, in[20]);  // a run amid noise
      ASSERT_EQ(run_length_encode(in), run_length_reference(in)) << alphabet << " " << size;
    }
  const Bytes big = random_bytes(100000, 9, 2);
  EXPECT_EQ(run_length_encode(big), run_length_reference(big));
}

TEST(ExrChunk, ChunksThatDoNotShrinkAreStoredRaw) {
  const Bytes noisy = random_bytes(4000, 2);
  Bytes packed;
  for (ExrCompression c : {ExrCompression::rle, ExrCompression::zip}) {
    const auto stored = encode_exr_chunk(c, 1, noisy.data(), noisy.size(), packed);
    EXPECT_EQ(stored.data(), noisy.data());
    EXPECT_EQ(stored.size(), noisy.size());
  }
}

TEST(ExrChunk, ZipChunksAreZlibStreamsOfThePredictedBytes) {
  Bytes ramp(6000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<unsigned char>(i / 40);
  Bytes packed;
  for (int level : {1, 3, 4, 9}) {
    const auto stored = encode_exr_chunk(ExrCompression::zip, level, ramp.data(), ramp.size(), packed);
    ASSERT_LT(stored.size(), ramp.size());
    Bytes inflated(ramp.size());
    uLongf size = static_cast<uLongf>(inflated.size());
    ASSERT_EQ(uncompress(inflated.data(), &size, stored.data(), static_cast<uLong>(stored.size())), Z_OK) << level;
    ASSERT_EQ(size, ramp.size());
    EXPECT_EQ(undo_split_and_predict(inflated), ramp) << level;
  }
  const auto stored = encode_exr_chunk(ExrCompression::rle, 1, ramp.data(), ramp.size(), packed);
  ASSERT_LT(stored.size(), ramp.size());
  EXPECT_EQ(undo_split_and_predict(run_length_decode(Bytes(stored.begin(), stored.end()))), ramp);
}

TEST(ExrChunk, LayoutIsScanlinesFromTheTopThenChannelsInListOrder) {
  // 2 x 3, row 0 at the bottom; channel "A" half, "B" float.
  const std::vector<float> a = {0, 1, 2, 3, 4, 5}, b = {10, 11, 12, 13, 14, 15};
  const ExrChannel ca{"A", a.data(), true}, cb{"B", b.data(), false};
  const ExrChunkLayout layout{2, 3, 16, {&ca, &cb}};
  ASSERT_EQ(layout.chunk_count(), 1);
  ASSERT_EQ(layout.line_bytes(), 2u * 2 + 2u * 4);
  Bytes out(layout.chunk_bytes(0));
  lay_out_exr_chunk(layout, 0, out.data());
  std::size_t at = 0;
  for (int y = 0; y < 3; ++y) {
    const int row = 2 - y;
    for (int x = 0; x < 2; ++x, at += 2) {
      std::uint16_t bits;
      std::memcpy(&bits, out.data() + at, 2);
      EXPECT_EQ(bits, Imath::half(a[static_cast<std::size_t>(row * 2 + x)]).bits());
    }
    for (int x = 0; x < 2; ++x, at += 4) {
      float v;
      std::memcpy(&v, out.data() + at, 4);
      EXPECT_EQ(v, b[static_cast<std::size_t>(row * 2 + x)]);
    }
  }
  // RLE: one scanline a chunk; the last ZIP chunk holds what is left.
  const ExrChunkLayout rle{2, 3, exr_lines_per_chunk(ExrCompression::rle), {&ca}};
  EXPECT_EQ(rle.chunk_count(), 3);
  const ExrChunkLayout zip{2, 45, exr_lines_per_chunk(ExrCompression::zip), {&ca}};
  EXPECT_EQ(zip.chunk_count(), 3);
  EXPECT_EQ(zip.lines(2), 13);
}

}  // namespace
}  // namespace corrode
