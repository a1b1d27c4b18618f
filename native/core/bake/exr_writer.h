// Writes images as single-part scanline OpenEXR files: float channels (32-bit, or 16-bit half
// where the caller asks) named by the caller (a layer's name, "R", "G", "B" for colour, "Y" for
// one value, as Blender reads them), ZIP or RLE compression (both lossless). Blender's first
// pixel row is the last EXR scanline, so rows are flipped on the way out and the image loads the
// right way up (shared reference blender-notes.md, "OpenEXR as Blender 3.4 reads it").
//
// The file goes through OpenEXRCore, OpenEXR's C library, which writes the header, the chunk
// table and the chunks it is handed; the chunks are laid out and compressed here
// (exr_chunk.h), many at once on TBB's threads, ZIP's deflate by ISA-L's igzip at levels 1 to
// 3 (deflate_piece.h). The bytes do not depend on the number of threads. The only file that
// includes OpenEXR.
#pragma once

#include <string>
#include <vector>

#include "core/bake/texel_image.h"

namespace corrode {

struct ExrChannel {
  std::string name;
  const float* values = nullptr;  // width * height, row 0 at the bottom
  bool half = false;              // stored as 16-bit half float (Imath's rounding, to nearest even)
};

// ZIP suits maps with smooth or repeated values; RLE (OpenEXR's byte-plane run lengths) suits
// 32-bit planes of noisy values, whose mantissa bytes zlib spends long on and barely shrinks: on
// the bench bake's height map RLE is 6x faster for a file 4 % larger.
enum class ExrCompression { zip, rle };

struct ExrOptions {
  int threads = 0;     // compression threads; 0: as many as the calling TBB arena has
  int zip_level = 4;   // deflate level of ZIP compression, 1..9: 1-3 igzip, 4-9 zlib (OpenEXR's default is 6)
  ExrCompression compression = ExrCompression::zip;
};

// Throws InvalidInput for an empty or inconsistent image, std::runtime_error when the file
// cannot be written (the message names the path).
void write_exr(const std::string& path, int width, int height, const std::vector<ExrChannel>& channels,
               const ExrOptions& options = {});
void write_exr(const std::string& path, const TexelImage& image, const ExrOptions& options = {});

}  // namespace corrode
