// 16-bit PNG files of baked maps (grey, grey + alpha, RGB or RGBA). Blender's first pixel row
// is the last PNG row, so rows are flipped on the way out and the map loads upright. The file
// is written directly (PNG 1.2: signature, IHDR, sRGB, IDAT, IEND), its rows deflated in
// parallel bands that join into one zlib stream; the bytes are the same on any thread count.
//
// Each channel is a plane (row 0 at the bottom, TexelImage) mapped to clamp(value·scale +
// offset, 0, 1), or the constant `offset` when it has no plane; sRGB channels get the sRGB
// transfer curve (IEC 61966-2-1) and the file an sRGB chunk. Rows use the Sub filter and a fast
// deflate (deflate_piece.h: ISA-L's igzip at levels 1 to 3): maps compress about as well as at
// zlib's default level, many times faster.
#pragma once

#include <string>
#include <vector>

namespace corrode {

struct PngChannel {
  const float* values = nullptr;  // width * height, or null for a constant channel
  float scale = 1, offset = 0;
  bool srgb = false;
};

struct PngOptions {
  int compression_level = 1;  // 0 stored, 1..3 igzip, 4..9 zlib (deflate_piece.h)
};

// Throws InvalidInput for 0 or more than 4 channels or a bad size, std::runtime_error when the
// file cannot be written (the message names the path).
void write_png16(const std::string& path, int width, int height, const std::vector<PngChannel>& channels,
                 const PngOptions& options = {});

// The sRGB encoding of a linear value in [0, 1].
double srgb_from_linear(double linear);

}  // namespace corrode
