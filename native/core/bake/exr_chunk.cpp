#include "core/bake/exr_chunk.h"

#include <Imath/half.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "core/bake/deflate_piece.h"

namespace corrode {

// EXR stores values little-endian; the layout copies them as they lie in memory.
static_assert(std::endian::native == std::endian::little, "exr_chunk.cpp assumes a little-endian host");

int exr_lines_per_chunk(ExrCompression compression) { return compression == ExrCompression::zip ? 16 : 1; }

int ExrChunkLayout::lines(int chunk) const {
  return std::min(lines_per_chunk, height - chunk * lines_per_chunk);
}

std::size_t ExrChunkLayout::line_bytes() const {
  std::size_t bytes = 0;
  for (const ExrChannel* c : channels) bytes += (c->half ? 2 : 4) * static_cast<std::size_t>(width);
  return bytes;
}

void lay_out_exr_chunk(const ExrChunkLayout& layout, int chunk, unsigned char* out) {
  const std::size_t w = static_cast<std::size_t>(layout.width);
  const int first = chunk * layout.lines_per_chunk, lines = layout.lines(chunk);
  for (int y = first; y < first + lines; ++y) {
    const std::size_t row = static_cast<std::size_t>(layout.height - 1 - y) * w;
    for (const ExrChannel* c : layout.channels) {
      const float* values = c->values + row;
      if (c->half) {
        // Imath's rounding (to nearest, ties to even), as OpenEXR's own writer converts.
        for (std::size_t x = 0; x < w; ++x) {
          const std::uint16_t bits = Imath::half(values[x]).bits();
          std::memcpy(out + 2 * x, &bits, 2);
        }
        out += 2 * w;
      } else {
        std::memcpy(out, values, 4 * w);
        out += 4 * w;
      }
    }
  }
}

namespace {

inline unsigned char delta(unsigned char here, unsigned char before) {
  return static_cast<unsigned char>(here - before + 128);
}

}  // namespace

// Split (s[k] = in[2k] for k < half, s[half + k] = in[2k + 1]) and predictor
// (out[k] = s[k] - s[k - 1] + 128) in one pass, each output byte from two input bytes.
void exr_split_and_predict(const unsigned char* in, std::size_t size, unsigned char* out) {
  if (size == 0) return;
  const std::size_t half = (size + 1) / 2, odd = size - half;
  unsigned char* const high = out + half;
  out[0] = in[0];
  if (odd > 0) high[0] = delta(in[1], in[2 * half - 2]);
  std::size_t k = 1;
#if defined(__SSE2__)
  // Sixteen k at a time: in[2k - 2, 2k + 32) gives the even and odd bytes and those before them.
  const __m128i low_bytes = _mm_set1_epi16(0x00ff), bias = _mm_set1_epi8(static_cast<char>(-128));
  for (; 2 * k + 32 <= size; k += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * k));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * k + 16));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * k - 2));
    const __m128i d = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + 2 * k + 14));
    const __m128i even = _mm_packus_epi16(_mm_and_si128(a, low_bytes), _mm_and_si128(b, low_bytes));
    const __m128i even_before = _mm_packus_epi16(_mm_and_si128(c, low_bytes), _mm_and_si128(d, low_bytes));
    const __m128i odd_here = _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8));
    const __m128i odd_before = _mm_packus_epi16(_mm_srli_epi16(c, 8), _mm_srli_epi16(d, 8));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), _mm_add_epi8(_mm_sub_epi8(even, even_before), bias));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(high + k), _mm_add_epi8(_mm_sub_epi8(odd_here, odd_before), bias));
  }
#endif
  for (std::size_t e = k; e < half; ++e) out[e] = delta(in[2 * e], in[2 * e - 2]);
  for (std::size_t o = k; o < odd; ++o) high[o] = delta(in[2 * o + 1], in[2 * o - 1]);
}

namespace {

// How many bytes from `from` on, up to `limit`, equal `byte`.
std::size_t same_bytes(const unsigned char* in, std::size_t from, std::size_t limit, unsigned char byte) {
  std::size_t p = from;
#if defined(__SSE2__)
  const __m128i b = _mm_set1_epi8(static_cast<char>(byte));
  for (; p + 16 <= limit; p += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + p));
    const unsigned differ = ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, b))) & 0xffffu;
    if (differ) return p + static_cast<std::size_t>(std::countr_zero(differ)) - from;
  }
#endif
  while (p < limit && in[p] == byte) ++p;
  return p - from;
}

// The first p in [from, limit) where three equal bytes begin (in[p] == in[p + 1] == in[p + 2],
// all before `size`), or limit.
std::size_t next_run(const unsigned char* in, std::size_t from, std::size_t limit, std::size_t size) {
  std::size_t p = from;
#if defined(__SSE2__)
  for (; p < limit && p + 18 <= size; p += 16) {  // bytes p .. p + 17
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + p));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + p + 1));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(in + p + 2));
    const __m128i equal = _mm_and_si128(_mm_cmpeq_epi8(a, b), _mm_cmpeq_epi8(b, c));
    const unsigned starts = static_cast<unsigned>(_mm_movemask_epi8(equal));
    if (starts) return std::min(limit, p + static_cast<std::size_t>(std::countr_zero(starts)));
  }
#endif
  for (; p < limit; ++p)
    if (p + 2 < size && in[p] == in[p + 1] && in[p + 1] == in[p + 2]) return p;
  return limit;
}

}  // namespace

std::size_t exr_run_length_encode(const unsigned char* in, std::size_t size, unsigned char* out) {
  constexpr std::size_t kMinRun = 3, kMaxRun = 128, kMaxLiteral = 127;
  std::size_t n = 0, start = 0;
  while (start < size) {
    const std::size_t run = 1 + same_bytes(in, start + 1, std::min(size, start + kMaxRun), in[start]);
    if (run >= kMinRun) {
      out[n++] = static_cast<unsigned char>(run - 1);
      out[n++] = in[start];
      start += run;
      continue;
    }
    // A literal: at least the one or two bytes just seen, up to where a run begins.
    const std::size_t end = next_run(in, start + run, std::min(size, start + kMaxLiteral), size);
    const std::size_t count = end - start;
    out[n++] = static_cast<unsigned char>(-static_cast<int>(count));
    std::memcpy(out + n, in + start, count);
    n += count;
    start = end;
  }
  return n;
}

std::span<const unsigned char> encode_exr_chunk(ExrCompression compression, int zip_level, const unsigned char* raw,
                                                std::size_t size, std::vector<unsigned char>& packed_buffer) {
  thread_local std::vector<unsigned char> predicted_buffer;
  thread_local DeflatedPiece piece;
  unsigned char* const predicted = grown(predicted_buffer, size);
  exr_split_and_predict(raw, size, predicted);
  std::size_t packed_size = 0;
  unsigned char* packed = nullptr;
  if (compression == ExrCompression::rle) {
    packed = grown(packed_buffer, exr_run_length_bound(size));
    packed_size = exr_run_length_encode(predicted, size, packed);
  } else {
    // A zlib stream (RFC 1950): header (deflate, 32 KiB window; 0x7801 is a multiple of 31),
    // raw deflate data, Adler-32 of the uncompressed bytes, big-endian.
    deflate_piece(predicted, size, /*last=*/true, zip_level, piece);
    packed_size = 2 + piece.bytes.size() + 4;
    packed = grown(packed_buffer, packed_size);
    packed[0] = 0x78;
    packed[1] = 0x01;
    std::copy(piece.bytes.begin(), piece.bytes.end(), packed + 2);
    for (std::size_t i = 0; i < 4; ++i)
      packed[2 + piece.bytes.size() + i] = static_cast<unsigned char>(piece.adler >> (24 - 8 * i));
  }
  if (packed_size >= size) return {raw, size};
  return {packed, packed_size};
}

}  // namespace corrode
