#include "core/bake/deflate_piece.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace corrode {
namespace {

// Bytes with long runs and noisy stretches, like filtered map rows.
std::vector<unsigned char> sample_bytes(std::size_t size) {
  std::vector<unsigned char> bytes(size);
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < size; ++i) {
    state = state * 1664525u + 1013904223u;
    bytes[i] = (i / 5000) % 2 ? static_cast<unsigned char>(state >> 24) : static_cast<unsigned char>(i / 700);
  }
  return bytes;
}

// Pieces joined after a zlib header, inflated by zlib itself (which checks the Adler-32 trailer).
std::vector<unsigned char> inflate_joined(const std::vector<DeflatedPiece>& pieces, std::size_t expected) {
  std::vector<unsigned char> stream = {0x78, 0x01};
  std::uint32_t adler = 1;
  for (const DeflatedPiece& p : pieces) {
    stream.insert(stream.end(), p.bytes.begin(), p.bytes.end());
    adler = combine_adler(adler, p.adler, p.raw_bytes);
  }
  for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(static_cast<unsigned char>(adler >> shift));
  std::vector<unsigned char> out(expected + 16);
  uLongf size = static_cast<uLongf>(out.size());
  EXPECT_EQ(uncompress(out.data(), &size, stream.data(), static_cast<uLong>(stream.size())), Z_OK);
  out.resize(size);
  return out;
}

TEST(DeflatePiece, PiecesAtEveryLevelJoinIntoOneZlibStream) {
  const std::vector<unsigned char> data = sample_bytes(300000);
  for (int level = 0; level <= 9; ++level) {
    std::vector<DeflatedPiece> pieces(3);
    const std::size_t cuts[] = {0, 100000, 170001, data.size()};
    for (std::size_t k = 0; k < 3; ++k)
      deflate_piece(data.data() + cuts[k], cuts[k + 1] - cuts[k], k == 2, level, pieces[k]);
    EXPECT_EQ(inflate_joined(pieces, data.size()), data) << "level " << level;
    std::size_t compressed = 0;
    for (const DeflatedPiece& p : pieces) compressed += p.bytes.size();
    if (level == 0)
      EXPECT_GT(compressed, data.size());  // stored
    else
      EXPECT_LT(compressed, data.size() * 3 / 4) << "level " << level;  // half the bytes are runs
  }
}

TEST(DeflatePiece, IncompressibleInputStillFits) {
  std::vector<unsigned char> noise(1 << 18);
  std::uint32_t state = 7;
  for (unsigned char& b : noise) b = static_cast<unsigned char>((state = state * 1103515245u + 12345u) >> 23);
  DeflatedPiece piece;
  deflate_piece(noise.data(), noise.size(), true, 1, piece);
  EXPECT_EQ(inflate_joined({piece}, noise.size()), noise);
  EXPECT_EQ(piece.adler, static_cast<std::uint32_t>(adler32(1, noise.data(), static_cast<uInt>(noise.size()))));
}

// Whether the upper halves of this thread's YMM registers are marked in use (XINUSE bit 2, read
// with XGETBV 1 where CPUID leaf 0xD says it can be); nullopt where that cannot be asked.
std::optional<bool> upper_vector_state_in_use() {
#if defined(__x86_64__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__builtin_cpu_supports("avx") || !__get_cpuid_count(0xD, 1, &a, &b, &c, &d) || !(a & (1u << 2)))
    return std::nullopt;
  unsigned low = 0, high = 0;
  asm volatile("xgetbv" : "=a"(low), "=d"(high) : "c"(1u));
  return (low & (1u << 2)) != 0;
#else
  return std::nullopt;
#endif
}

TEST(DeflatePiece, LeavesNoUpperVectorStateBehind) {
  // Left in use, it slows every later SSE instruction of the thread (deflate_piece.cpp).
  if (!upper_vector_state_in_use()) GTEST_SKIP() << "this CPU cannot tell whether the AVX state is in use";
  const std::vector<unsigned char> data = sample_bytes(1 << 18);
  for (int level : {0, 1, 2, 3, 6}) {
    DeflatedPiece piece;
    deflate_piece(data.data(), data.size(), true, level, piece);
    const std::optional<bool> in_use = upper_vector_state_in_use();
    EXPECT_FALSE(*in_use) << "level " << level;
  }
}

// The same bytes on a thread that deflated other pieces before as on a fresh one. (The stream
// object igzip works in is zeroed before each piece; without that, valgrind reports igzip
// reading uninitialised fields of it, and pieces deflated after other work on a thread came out
// different. This test does not recreate that thread's stack: valgrind is the check for it.)
TEST(DeflatePiece, TheBytesDoNotDependOnWhatTheThreadDeflatedBefore) {
  const std::vector<unsigned char> data = sample_bytes(300000);
  for (int level : {1, 2, 3}) {
    DeflatedPiece fresh;
    std::thread([&] { deflate_piece(data.data(), data.size(), false, level, fresh); }).join();
    for (std::size_t small : {16, 384, 4000}) {
      DeflatedPiece before, after;
      std::thread([&] {
        for (int k = 0; k < 3; ++k) deflate_piece(data.data() + 1000 * k, small, k == 2, level, before);
        deflate_piece(data.data(), data.size(), false, level, after);
      }).join();
      EXPECT_EQ(after.bytes, fresh.bytes) << "level " << level << ", after pieces of " << small << " bytes";
    }
  }
}

TEST(DeflatePiece, RefusesLevelsOutOfRange) {
  const unsigned char byte = 0;
  DeflatedPiece piece;
  EXPECT_THROW(deflate_piece(&byte, 1, true, -1, piece), std::invalid_argument);
  EXPECT_THROW(deflate_piece(&byte, 1, true, 10, piece), std::invalid_argument);
}

}  // namespace
}  // namespace corrode
