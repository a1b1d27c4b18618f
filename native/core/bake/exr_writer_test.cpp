#include "core/bake/exr_writer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/util/errors.h"
#include "testing/scratch_path.h"

namespace corrode {
namespace {

TEST(ExrWriter, ChannelsRoundTripAndTheBottomRowIsTheLastScanline) {
  TexelImage image{3, 2, {"hematite", "loss"}, {{1, 2, 3, 4, 5, 6}, {0.5f, 0.5f, 0.5f, 9, 9, 9}}};
  const auto path = scratch_path("exr_writer_test.exr");
  write_exr(path, image);
  Imf::InputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  EXPECT_EQ(window.max.x - window.min.x + 1, 3);
  EXPECT_EQ(window.max.y - window.min.y + 1, 2);
  EXPECT_NE(file.header().channels().findChannel("hematite"), nullptr);
  EXPECT_NE(file.header().channels().findChannel("loss"), nullptr);
  std::vector<float> hematite(6), loss(6);
  Imf::FrameBuffer frame;
  frame.insert("hematite", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(hematite.data()), 4, 12));
  frame.insert("loss", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(loss.data()), 4, 12));
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  // Scanline 0 (top) holds Blender's row 1.
  EXPECT_EQ(hematite, (std::vector<float>{4, 5, 6, 1, 2, 3}));
  EXPECT_EQ(loss, (std::vector<float>{9, 9, 9, 0.5f, 0.5f, 0.5f}));
  std::remove(path.c_str());
}

TEST(ExrWriter, RefusesInconsistentImagesAndUnwritablePaths) {
  EXPECT_THROW(write_exr("/tmp/x.exr", TexelImage{}), InvalidInput);
  EXPECT_THROW(write_exr("/tmp/x.exr", TexelImage{2, 2, {"a"}, {{1, 2, 3}}}), InvalidInput);
  EXPECT_THROW(write_exr("/nonexistent-dir/x.exr", TexelImage{1, 1, {"a"}, {{1}}}), std::runtime_error);
}

TEST(ExrWriter, TallImagesFlipAcrossBlocksAndColourChannelsKeepTheirNames) {
  // 600 rows: more than one block of scanlines. Value = Blender row index.
  const int w = 2, h = 600;
  std::vector<float> r(static_cast<std::size_t>(w * h)), y(r.size(), 0.5f);
  for (int row = 0; row < h; ++row)
    for (int x = 0; x < w; ++x) r[static_cast<std::size_t>(row * w + x)] = static_cast<float>(row);
  const auto path = scratch_path("exr_tall.exr");
  write_exr(path, w, h, {{"R", r.data()}, {"G", y.data()}, {"B", y.data()}}, ExrOptions{2, 1});
  Imf::InputFile file(path.c_str());
  EXPECT_NE(file.header().channels().findChannel("R"), nullptr);
  EXPECT_NE(file.header().channels().findChannel("B"), nullptr);
  std::vector<float> back(r.size());
  Imf::FrameBuffer frame;
  frame.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(back.data()), 4, 4 * w));
  file.setFrameBuffer(frame);
  file.readPixels(0, h - 1);
  for (int line = 0; line < h; ++line) ASSERT_EQ(back[static_cast<std::size_t>(line * w)], static_cast<float>(h - 1 - line)) << line;
  EXPECT_THROW(write_exr(path, w, h, {{"R", r.data()}, {"R", r.data()}}), InvalidInput);
  EXPECT_THROW(write_exr(path, w, h, {{"R", nullptr}}), InvalidInput);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace corrode
