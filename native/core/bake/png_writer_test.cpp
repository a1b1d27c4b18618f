#include "core/bake/png_writer.h"

#include <gtest/gtest.h>
#include <png.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode {
namespace {

struct ReadBack {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, channels = 0;
  bool srgb = false;
  std::vector<std::vector<std::uint16_t>> rows;  // file order: top row first
};

// libpng's own reader, raw samples (no gamma or colour transform).
ReadBack read_png(const std::string& path) {
  ReadBack out;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw std::runtime_error("cannot open " + path);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(file);
    throw std::runtime_error("bad png " + path);
  }
  png_init_io(png, file);
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  out.bit_depth = png_get_bit_depth(png, info);
  out.color_type = png_get_color_type(png, info);
  out.channels = png_get_channels(png, info);
  int intent = 0;
  out.srgb = png_get_sRGB(png, info, &intent) != 0;
  png_bytepp rows = png_get_rows(png, info);
  for (png_uint_32 y = 0; y < out.height; ++y) {
    std::vector<std::uint16_t> row;
    for (png_uint_32 i = 0; i < out.width * static_cast<png_uint_32>(out.channels); ++i)
      row.push_back(static_cast<std::uint16_t>((rows[y][2 * i] << 8) | rows[y][2 * i + 1]));
    out.rows.push_back(row);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(file);
  return out;
}

std::string temp(const char* name) { return scratch_path(name); }

TEST(PngWriter, SixteenBitGreyRowsFlippedSoTheBottomRowIsLast) {
  const std::vector<float> plane{0, 0.5f, 1, /* row 1 */ 0.25f, 2, -1};
  const std::string path = temp("corrode_png_grey.png");
  write_png16(path, 3, 2, {{plane.data()}});
  const ReadBack png = read_png(path);
  EXPECT_EQ(png.width, 3u);
  EXPECT_EQ(png.bit_depth, 16);
  EXPECT_EQ(png.color_type, PNG_COLOR_TYPE_GRAY);
  EXPECT_FALSE(png.srgb);
  EXPECT_EQ(png.rows[0], (std::vector<std::uint16_t>{16384, 65535, 0}));  // Blender's row 1, clamped
  EXPECT_EQ(png.rows[1], (std::vector<std::uint16_t>{0, 32768, 65535}));
  std::remove(path.c_str());
}

TEST(PngWriter, RgbaWithTheSrgbCurveScaleOffsetAndConstants) {
  const std::vector<float> colour{0.2140411f}, other{0.25f};
  const std::string path = temp("corrode_png_rgba.png");
  write_png16(path, 1, 1, {{colour.data(), 1, 0, true}, {nullptr, 1, 1, false}, {other.data(), -1, 1, false},
                           {other.data(), 2, 0, false}});
  const ReadBack png = read_png(path);
  EXPECT_EQ(png.color_type, PNG_COLOR_TYPE_RGB_ALPHA);
  EXPECT_TRUE(png.srgb);
  EXPECT_NEAR(png.rows[0][0], 0.5 * 65535, 2);  // linear 0.214 is sRGB 0.5
  EXPECT_EQ(png.rows[0][1], 65535);
  EXPECT_EQ(png.rows[0][2], 49151);  // 1 - 0.25
  EXPECT_EQ(png.rows[0][3], 32768);  // 2 * 0.25
  EXPECT_NEAR(srgb_from_linear(0.0031308), 0.04045, 1e-5);
  std::remove(path.c_str());
}

TEST(PngWriter, TabulatedSrgbCurveGivesTheExactSixteenBitCodes) {
  // Dense near the curve's toe (where its bend is sharpest) and across the whole range.
  std::vector<float> linear;
  for (int i = 0; i < 4096; ++i) linear.push_back(static_cast<float>(i) / 4095.0f);
  for (int i = 0; i < 4096; ++i) linear.push_back(0.002f + 0.003f * static_cast<float>(i) / 4095.0f);
  const std::string path = temp("corrode_png_srgb_curve.png");
  write_png16(path, static_cast<int>(linear.size()), 1, {{linear.data(), 1, 0, true}});
  const ReadBack png = read_png(path);
  int off_by_one = 0;
  for (std::size_t i = 0; i < linear.size(); ++i) {
    const double exact = srgb_from_linear(static_cast<double>(linear[i])) * 65535.0 + 0.5;
    const int code = png.rows[0][i], expected = static_cast<int>(exact);
    EXPECT_LE(std::abs(code - expected), 1) << "at linear " << linear[i];
    if (code != expected) {
      ++off_by_one;  // only where the exact value lies within rounding of a half step
      const double fraction = exact - std::floor(exact);
      EXPECT_LT(std::min(fraction, 1.0 - fraction), 1e-2) << "at linear " << linear[i];
    }
  }
  EXPECT_LE(off_by_one, 20);  // of 8192
  std::remove(path.c_str());
}

TEST(PngWriter, ManyBandsJoinIntoOneStreamWithTheSameBytesOnAnyThreadCount) {
  // 700 x 900 RGBA: 5601 filtered bytes a row, 46 rows a band, 20 bands (the last one short).
  const int w = 700, h = 900;
  std::vector<std::vector<float>> planes(4, std::vector<float>(static_cast<std::size_t>(w) * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c)
        planes[static_cast<std::size_t>(c)][static_cast<std::size_t>(y) * w + x] =
            static_cast<float>(0.5 + 0.5 * std::sin(0.013 * x * (c + 1) + 0.007 * y * (4 - c)));
  std::vector<PngChannel> channels;
  for (const auto& p : planes) channels.push_back({p.data()});
  const std::string one = temp("corrode_png_bands_1.png"), two = temp("corrode_png_bands_2.png");
  {
    const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    write_png16(one, w, h, channels);
  }
  write_png16(two, w, h, channels);
  const ReadBack png = read_png(two);  // libpng checks the CRCs and the zlib stream's Adler-32
  ASSERT_EQ(png.rows.size(), static_cast<std::size_t>(h));
  for (int y : {0, 45, 46, 47, 451, 899})
    for (int x : {0, 1, 350, 699})
      for (int c = 0; c < 4; ++c) {
        const float v = planes[static_cast<std::size_t>(c)][static_cast<std::size_t>(h - 1 - y) * w + x];
        EXPECT_EQ(png.rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x) * 4 + c],
                  static_cast<std::uint16_t>(v * 65535.0 + 0.5));
      }
  std::ifstream a(one, std::ios::binary), b(two, std::ios::binary);
  const std::string bytes_one((std::istreambuf_iterator<char>(a)), {}), bytes_two((std::istreambuf_iterator<char>(b)), {});
  EXPECT_GT(bytes_one.size(), 1000u);
  EXPECT_EQ(bytes_one, bytes_two);
  std::remove(one.c_str());
  std::remove(two.c_str());
}

TEST(PngWriter, RefusesBadImagesAndUnwritablePaths) {
  const std::vector<float> plane{0};
  EXPECT_THROW(write_png16(temp("x.png"), 1, 1, {}), InvalidInput);
  EXPECT_THROW(write_png16(temp("x.png"), 0, 1, {{plane.data()}}), InvalidInput);
  EXPECT_THROW(write_png16(temp("x.png"), 1, 1, std::vector<PngChannel>(5, {plane.data()})), InvalidInput);
  EXPECT_THROW(write_png16("/nonexistent-dir/x.png", 1, 1, {{plane.data()}}), std::runtime_error);
}

}  // namespace
}  // namespace corrode
