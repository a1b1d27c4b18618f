#include "core/bake/png_writer.h"

#include <zlib.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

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
// (a fresh dictionary, ending in a sync flush so the next band's blocks follow on a byte
// boundary, the last one finishing the stream), and the bands' raw deflate data are joined into
// one zlib stream with the Adler-32 of the whole (adler32_combine). Every row uses the Sub
// filter (PNG 1.2 sect. 6.3: each byte less the byte of the previous pixel), which needs no
// other row, so a band starts anywhere.
constexpr std::size_t kBandBytes = std::size_t{1} << 18;  // filtered bytes per band, about

struct Band {
  std::vector<unsigned char> deflated;
  uLong adler = 1;
  std::size_t raw_bytes = 0;
};

// File rows [first, first + count) as filtered 16-bit big-endian samples, deflated.
void deflate_band(const RowSource& source, int first, int count, bool last, int level, Band& band) {
  const std::size_t n = static_cast<std::size_t>(source.channels);
  const std::size_t row_bytes = static_cast<std::size_t>(source.width) * n * 2;
  const std::size_t bpp = n * 2;
  const SrgbTable& srgb = srgb_table();
  std::vector<unsigned char> raw(row_bytes), filtered((row_bytes + 1) * static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const int file_row = first + k;
    const std::size_t source_row = static_cast<std::size_t>(source.height - 1 - file_row) * static_cast<std::size_t>(source.width);
    for (std::size_t c = 0; c < n; ++c) {
      const PngChannel& ch = (*source.planes)[c];
      for (int x = 0; x < source.width; ++x) {
        double v = ch.values ? static_cast<double>(ch.values[source_row + static_cast<std::size_t>(x)]) * ch.scale + ch.offset
                             : static_cast<double>(ch.offset);
        if (!(v > 0)) v = 0;  // NaN too
        v = std::min(v, 1.0);
        if (ch.srgb) v = srgb(v);
        const auto q = static_cast<std::uint16_t>(v * 65535.0 + 0.5);
        unsigned char* sample = raw.data() + (static_cast<std::size_t>(x) * n + c) * 2;
        sample[0] = static_cast<unsigned char>(q >> 8);
        sample[1] = static_cast<unsigned char>(q & 0xff);
      }
    }
    unsigned char* out = filtered.data() + static_cast<std::size_t>(k) * (row_bytes + 1);
    out[0] = 1;  // Sub
    for (std::size_t i = 0; i < row_bytes; ++i)
      out[1 + i] = static_cast<unsigned char>(raw[i] - (i >= bpp ? raw[i - bpp] : 0));
  }
  band.raw_bytes = filtered.size();
  band.adler = adler32_z(1L, filtered.data(), filtered.size());

  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  band.deflated.resize(deflateBound(&z, static_cast<uLong>(filtered.size())) + 16);
  z.next_in = filtered.data();
  z.avail_in = static_cast<uInt>(filtered.size());
  z.next_out = band.deflated.data();
  z.avail_out = static_cast<uInt>(band.deflated.size());
  const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool done = last ? status == Z_STREAM_END : status == Z_OK && z.avail_in == 0;
  band.deflated.resize(band.deflated.size() - z.avail_out);
  deflateEnd(&z);
  if (!done) throw std::runtime_error("deflate failed");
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

bool write_file(std::FILE* file, const RowSource& source, bool srgb, const std::vector<Band>& bands) {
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
  if (!write_chunk(file, "IDAT", zlib_header, 2)) return false;
  uLong adler = 1;
  for (const Band& band : bands) {
    if (!band.deflated.empty() && !write_chunk(file, "IDAT", band.deflated.data(), band.deflated.size())) return false;
    adler = adler32_combine(adler, band.adler, static_cast<z_off_t>(band.raw_bytes));
  }
  std::vector<unsigned char> trailer;
  put32(trailer, static_cast<std::uint32_t>(adler));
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
  std::vector<Band> bands(static_cast<std::size_t>(band_count));
  tbb::parallel_for(0, band_count, [&](int b) {
    const int first = b * band_rows;
    deflate_band(source, first, std::min(band_rows, height - first), b + 1 == band_count, options.compression_level,
                 bands[static_cast<std::size_t>(b)]);
  });
  const bool srgb = std::any_of(channels.begin(), channels.end(), [](const PngChannel& c) { return c.srgb; });

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  const bool written = write_file(file, source, srgb, bands);
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::remove(path.c_str());
    throw std::runtime_error("cannot write '" + path + "': write error");
  }
}

}  // namespace corrode
