// One chunk of a scanline OpenEXR file, made ready to store: its pixels laid out as OpenEXR
// stores them, then packed the way OpenEXR's ZIP and RLE readers undo. Each chunk stands on its
// own, so exr_writer.cpp packs many at once and writes them in order.
//
// A chunk's uncompressed bytes (OpenEXR file layout, "Scan Line Based Images"): for each of its
// scanlines from the top, for each channel in the channel list's order (sorted by name), that
// scanline's values, little-endian, 2 bytes a half, 4 a float.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/bake/exr_writer.h"

namespace corrode {

// Scanlines per chunk, fixed by the compression (OpenEXR: ZIP 16, RLE 1).
int exr_lines_per_chunk(ExrCompression compression);

struct ExrChunkLayout {
  int width = 0, height = 0;
  int lines_per_chunk = 1;
  std::vector<const ExrChannel*> channels;  // in the file's channel-list order

  int chunk_count() const { return (height + lines_per_chunk - 1) / lines_per_chunk; }
  int lines(int chunk) const;           // the last chunk may hold fewer
  std::size_t line_bytes() const;       // every channel of one scanline
  std::size_t chunk_bytes(int chunk) const { return line_bytes() * static_cast<std::size_t>(lines(chunk)); }
};

// Chunk `chunk`'s uncompressed bytes into out (chunk_bytes(chunk) of them). Scanline y holds
// the caller's row height - 1 - y: callers give row 0 at the bottom, EXR's first scanline is the top.
void lay_out_exr_chunk(const ExrChunkLayout& layout, int chunk, unsigned char* out);

// OpenEXR's preprocessing for ZIP and RLE (OpenEXRCore internal_zip.c, internal_rle.c): the
// bytes at even offsets, then those at odd offsets (the high bytes of the values gather), then
// each byte but the first replaced by its difference from the one before, plus 128, modulo 256.
// `out` holds `size` bytes and must not overlap `in`.
void exr_split_and_predict(const unsigned char* in, std::size_t size, unsigned char* out);

// OpenEXR's run-length records (internal_rle.c): a run of 3 to 128 equal bytes is
// (length - 1, byte); anything else is (-count, count bytes) for 1 to 127 bytes. Records are
// made greedily from the start, a literal ending where a run of 3 begins. Returns the size;
// `out` must hold exr_run_length_bound(size) bytes.
std::size_t exr_run_length_encode(const unsigned char* in, std::size_t size, unsigned char* out);
inline std::size_t exr_run_length_bound(std::size_t size) { return size + (size + 126) / 127; }

// The bytes of `buffer`, at least `size` of them. It only grows, so that a buffer kept from chunk to
// chunk is not zero-filled again for each (resize down then up would).
inline unsigned char* grown(std::vector<unsigned char>& buffer, std::size_t size) {
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

// The bytes to store for a chunk whose uncompressed bytes are raw[0, size): ZIP, a zlib stream
// (deflate_piece at zip_level, 1 to 3 by igzip); RLE, the records above; either after
// exr_split_and_predict. When packing does not make the chunk smaller, the raw bytes themselves:
// OpenEXR's readers take a chunk as big as its uncompressed size as stored uncompressed
// (OpenEXRCore decoding.c decompress_data). The span points into `raw` or `packed`, which is
// grown as needed and best kept from chunk to chunk (the predicted bytes are kept by each thread).
std::span<const unsigned char> encode_exr_chunk(ExrCompression compression, int zip_level, const unsigned char* raw,
                                                std::size_t size, std::vector<unsigned char>& packed);

}  // namespace corrode
