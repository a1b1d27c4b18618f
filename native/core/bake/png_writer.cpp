#include "core/bake/png_writer.h"

#include <zlib.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

#include "core/bake/deflate_piece.h"
#include "core/util/errors.h"

namespace corrode {

double srgb_from_linear(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

namespace {

// The sRGB curve at 65537 evenly spaced points of [0, 1], interpolated linearly: the error
// (h^2 / 8 * |f''|, largest just above the curve's linear toe) stays below 1e-7, under a hundredth of
// a 16-bit step (a code changes only where the exact value lies that close to a rounding
// boundary), at a tenth of the cost of pow().
class SrgbTable {
 public:
  SrgbTable() : values_(kSteps + 1) {
    for (std::size_t i = 0; i <= kSteps; ++i) values_[i] = srgb_from_linear(static_cast<double>(i) / kSteps);
  }
  double operator()(double x) const {  // x in [0, 1]
    const double at = x * kSteps;
    const std::size_t i = std::min(static_cast<std::size_t>(at), kSteps - 1);
    const double t = at - static_cast<double>(i);
    return values_[i] + t * (values_[i + 1] - values_[i]);
  }

 private:
  static constexpr std::size_t kSteps = 65536;
  std::vector<double> values_;
};

const SrgbTable& srgb_table() {
  static const SrgbTable table;
  return table;
}

// The planes of a file and its size.
struct RowSource {
  int width, height, channels;
  const std::vector<PngChannel>* planes;
};

// The file is written here rather than through libpng so that its deflate stream can be made in
// parallel: the rows are cut into bands of a fixed size (from the image's width alone, so the
// bytes do not depend on the number of threads), each band is filtered and deflated on its own
// (deflate_piece.h: a fresh dictionary, ending on a byte boundary, the last one finishing the
// stream), and the bands' raw deflate data are joined into one zlib stream with the Adler-32 of
// the whole. Every row uses the Sub filter (PNG 1.2 sect. 6.3: each byte less the byte of the
// previous pixel), which needs no other row, so a band starts anywhere.
constexpr std::size_t kBandBytes = std::size_t{1} << 18;  // filtered bytes per band, about

// v clamped to [0, 1], a NaN to 0, without branches: on noisy maps a branch here is mispredicted
// for every other sample (maxsd returns its second operand when either is a NaN).
inline double clamp_unit(double v) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_min_sd(_mm_max_sd(_mm_set_sd(v), _mm_setzero_pd()), _mm_set_sd(1.0)));
#else
  v = v > 0 ? v : 0.0;
  return v < 1.0 ? v : 1.0;
#endif
}

// One channel of a row as 16-bit codes.
template <bool kSrgb>
void quantize_row(const float* values, double scale, double offset, int width, std::uint16_t* codes) {
  const SrgbTable& srgb = srgb_table();
  int x = 0;
#if defined(__SSE2__)
  if constexpr (!kSrgb) {  // two samples at a time, the same double arithmetic as below
    const __m128d s = _mm_set1_pd(scale), o = _mm_set1_pd(offset), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    const __m128d full = _mm_set1_pd(65535.0), half = _mm_set1_pd(0.5);
    for (; x + 2 <= width; x += 2) {
      // Two floats by one unaligned 64-bit load.
      const __m128d f = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(values + x))));
      const __m128d v = _mm_min_pd(_mm_max_pd(_mm_add_pd(_mm_mul_pd(f, s), o), zero), one);
      const __m128i q = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(v, full), half));
      codes[x] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(q));
      codes[x + 1] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_srli_si128(q, 4)));
    }
  }
#endif
  for (; x < width; ++x) {
    double v = clamp_unit(static_cast<double>(values[x]) * scale + offset);
    if constexpr (kSrgb) v = srgb(v);
    codes[x] = static_cast<std::uint16_t>(static_cast<std::int32_t>(v * 65535.0 + 0.5));
  }
}

void quantize_channel(const PngChannel& ch, std::size_t first, int width, std::uint16_t* codes) {
  if (!ch.values) {  // the constant `offset`: one code for the whole row
    if (ch.srgb)
      quantize_row<true>(&ch.offset, 1.0, 0.0, 1, codes);
    else
      quantize_row<false>(&ch.offset, 1.0, 0.0, 1, codes);
    std::fill(codes + 1, codes + width, codes[0]);
  } else if (ch.srgb) {
    quantize_row<true>(ch.values + first, ch.scale, ch.offset, width, codes);
  } else {
    quantize_row<false>(ch.values + first, ch.scale, ch.offset, width, codes);
  }
}

// File rows [first, first + count) as filtered 16-bit big-endian samples, deflated.
void deflate_band(const RowSource& source, int first, int count, bool last, int level, DeflatedPiece& band) {
  const std::size_t n = static_cast<std::size_t>(source.channels), width = static_cast<std::size_t>(source.width);
  const std::size_t samples = width * n, row_bytes = samples * 2;
  // Kept by each thread from band to band: no fresh pages for every band.
  thread_local std::vector<std::uint16_t> code_buffer;
  thread_local std::vector<unsigned char> filter_buffer;
  code_buffer.resize(samples + width);
  filter_buffer.resize((row_bytes + 1) * static_cast<std::size_t>(count));
  std::uint16_t* const __restrict codes = code_buffer.data();          // a row, pixel-interleaved
  std::uint16_t* const __restrict channel = code_buffer.data() + samples;  // one channel of it
  unsigned char* const __restrict filtered = filter_buffer.data();
  for (int k = 0; k < count; ++k) {
    const int file_row = first + k;
    const std::size_t source_row = static_cast<std::size_t>(source.height - 1 - file_row) * width;
    for (std::size_t c = 0; c < n; ++c) {
      quantize_channel((*source.planes)[c], source_row, source.width, channel);
      for (std::size_t x = 0; x < width; ++x) codes[x * n + c] = channel[x];
    }
    // Sub: byte 2j (2j + 1) of the row less byte 2(j - n) (2(j - n) + 1), one pixel back.
    unsigned char* const out = filtered + static_cast<std::size_t>(k) * (row_bytes + 1);
    out[0] = 1;
    for (std::size_t j = 0; j < samples; ++j) {
      const unsigned here = codes[j], before = j >= n ? codes[j - n] : 0u;
      out[1 + 2 * j] = static_cast<unsigned char>((here >> 8) - (before >> 8));
      out[2 + 2 * j] = static_cast<unsigned char>(here - before);
    }
  }
  deflate_piece(filtered, filter_buffer.size(), last, level, band);
}

void put32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

// One PNG chunk: length, type, data, CRC-32 of type and data (PNG 1.2 sect. 3.2).
bool write_chunk(std::FILE* file, const char* type, const unsigned char* data, std::size_t size) {
  std::vector<unsigned char> head;
  put32(head, static_cast<std::uint32_t>(size));
  head.insert(head.end(), type, type + 4);
  uLong crc = crc32_z(0L, head.data() + 4, 4);
  if (size) crc = crc32_z(crc, data, size);
  std::vector<unsigned char> tail;
  put32(tail, static_cast<std::uint32_t>(crc));
  return std::fwrite(head.data(), 1, head.size(), file) == head.size() &&
         (size == 0 || std::fwrite(data, 1, size, file) == size) &&
         std::fwrite(tail.data(), 1, tail.size(), file) == tail.size();
}

// Signature, header chunks and the zlib stream's two-byte header (in an IDAT of its own).
bool write_head(std::FILE* file, const RowSource& source, bool srgb) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char kColorType[] = {0, 4, 2, 6};  // grey, grey + alpha, RGB, RGBA
  std::vector<unsigned char> header;
  put32(header, static_cast<std::uint32_t>(source.width));
  put32(header, static_cast<std::uint32_t>(source.height));
  // bit depth, colour type, deflate, adaptive filtering, no interlace
  header.insert(header.end(), {16, kColorType[source.channels - 1], 0, 0, 0});
  if (std::fwrite(kSignature, 1, 8, file) != 8 || !write_chunk(file, "IHDR", header.data(), header.size())) return false;
  const unsigned char intent = 0;  // perceptual
  if (srgb && !write_chunk(file, "sRGB", &intent, 1)) return false;
  // zlib header: deflate with a 32 KiB window, no preset dictionary (0x7801 is a multiple of 31).
  const unsigned char zlib_header[2] = {0x78, 0x01};
  return write_chunk(file, "IDAT", zlib_header, 2);
}

// The Adler-32 of the whole stream, then the end.
bool write_tail(std::FILE* file, std::uint32_t adler) {
  std::vector<unsigned char> trailer;
  put32(trailer, adler);
  return write_chunk(file, "IDAT", trailer.data(), trailer.size()) && write_chunk(file, "IEND", nullptr, 0);
}

}  // namespace

void write_png16(const std::string& path, int width, int height, const std::vector<PngChannel>& channels,
                 const PngOptions& options) {
  if (channels.empty() || channels.size() > 4) throw InvalidInput("write_png16: 1 to 4 channels are needed");
  if (width < 1 || height < 1) throw InvalidInput("write_png16: the image is empty");
  if (options.compression_level < 0 || options.compression_level > 9)
    throw InvalidInput("write_png16: compression level must be in [0, 9]");
  const RowSource source{width, height, static_cast<int>(channels.size()), &channels};
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels.size() * 2 + 1;
  const int band_rows = static_cast<int>(std::max<std::size_t>(1, kBandBytes / row_bytes));
  const int band_count = (height + band_rows - 1) / band_rows;
  const bool srgb = std::any_of(channels.begin(), channels.end(), [](const PngChannel& c) { return c.srgb; });

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  bool written = write_head(file, source, srgb);
  // Bands deflated in parallel and written in order as they come: only the bands in flight are
  // held, and the file grows while later bands are still being deflated.
  std::uint32_t adler = 1;
  int next = 0;
  const auto bands = tbb::make_filter<void, int>(tbb::filter_mode::serial_in_order, [&](tbb::flow_control& control) {
    if (next == band_count || !written) control.stop();
    return next++;
  });
  const auto deflated = tbb::make_filter<int, DeflatedPiece>(tbb::filter_mode::parallel, [&](int b) {
    const int first = b * band_rows;
    DeflatedPiece band;
    deflate_band(source, first, std::min(band_rows, height - first), b + 1 == band_count, options.compression_level, band);
    return band;
  });
  const auto appended = tbb::make_filter<DeflatedPiece, void>(tbb::filter_mode::serial_in_order, [&](const DeflatedPiece& band) {
    written = written && (band.bytes.empty() || write_chunk(file, "IDAT", band.bytes.data(), band.bytes.size()));
    adler = combine_adler(adler, band.adler, band.raw_bytes);
  });
  try {
    tbb::parallel_pipeline(static_cast<std::size_t>(4 * tbb::this_task_arena::max_concurrency()), bands & deflated & appended);
  } catch (...) {
    std::fclose(file);
    std::remove(path.c_str());
    throw;
  }
  written = written && write_tail(file, adler);
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(path.c_str());
    throw std::runtime_error("cannot write '" + path + "': write error");
  }
}

}  // namespace corrode
