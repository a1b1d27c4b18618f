#include "core/bake/exr_writer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <Imath/half.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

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

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every channel of `path` read back by OpenEXR's own reader equals what was given, exactly:
// a half channel holds Imath's half of each value.
void expect_reads_back(const std::string& path, int w, int h, const std::vector<ExrChannel>& channels) {
  Imf::InputFile file(path.c_str());
  const std::size_t texels = static_cast<std::size_t>(w * h);
  std::vector<std::vector<float>> floats(channels.size(), std::vector<float>(texels));
  std::vector<std::vector<Imath::half>> halves(channels.size(), std::vector<Imath::half>(texels));
  Imf::FrameBuffer frame;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Imf::Channel* channel = file.header().channels().findChannel(channels[c].name);
    ASSERT_NE(channel, nullptr) << channels[c].name;
    EXPECT_EQ(channel->type, channels[c].half ? Imf::HALF : Imf::FLOAT);
    if (channels[c].half)
      frame.insert(channels[c].name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves[c].data()), 2, 2 * w));
    else
      frame.insert(channels[c].name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(floats[c].data()), 4, 4 * w));
  }
  file.setFrameBuffer(frame);
  file.readPixels(0, h - 1);
  for (std::size_t c = 0; c < channels.size(); ++c)
    for (int line = 0; line < h; ++line)
      for (int x = 0; x < w; ++x) {
        const std::size_t at = static_cast<std::size_t>(line * w + x);
        const float given = channels[c].values[static_cast<std::size_t>((h - 1 - line) * w + x)];
        if (channels[c].half)
          ASSERT_EQ(halves[c][at].bits(), Imath::half(given).bits()) << channels[c].name << " " << x << "," << line;
        else
          ASSERT_EQ(floats[c][at], given) << channels[c].name << " " << x << "," << line;
      }
}

TEST(ExrWriter, EveryCodecAndPixelTypeReadsBackExactlyInOpenExr) {
  // 45 rows: the last ZIP chunk holds 13 scanlines. Channels out of name order: the file lists
  // them sorted and each chunk must follow that order.
  const int w = 37, h = 45;
  const std::size_t texels = static_cast<std::size_t>(w * h);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-3.f, 3.f);
  std::vector<float> noise(texels), flat(texels, 0.25f), ramp(texels);
  for (float& v : noise) v = value(random);
  for (std::size_t i = 0; i < texels; ++i) ramp[i] = static_cast<float>(i) * 0.001f;
  for (ExrCompression compression : {ExrCompression::zip, ExrCompression::rle})
    for (bool half : {false, true}) {
      const std::vector<ExrChannel> channels = {
          {"Y", noise.data(), half}, {"B", flat.data(), half}, {"A", ramp.data(), half}};
      std::string first;
      for (int threads : {1, 2}) {
        const auto path = scratch_path("exr_codecs_" + std::to_string(threads) + ".exr");
        write_exr(path, w, h, channels, ExrOptions{threads, 1, compression});
        {
          Imf::InputFile file(path.c_str());
          std::vector<std::string> names;
          for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
            names.push_back(it.name());
          EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "Y"}));
          const bool zip = compression == ExrCompression::zip;
          EXPECT_EQ(file.header().compression(), zip ? Imf::ZIP_COMPRESSION : Imf::RLE_COMPRESSION);
        }
        expect_reads_back(path, w, h, channels);
        const std::string bytes = file_bytes(path);
        if (threads == 1)
          first = bytes;
        else
          EXPECT_EQ(bytes, first) << "the file depends on the number of threads";
        std::remove(path.c_str());
      }
    }
}

TEST(ExrWriter, IncompressibleChunksAreStoredAsTheyAreAndReadBack) {
  // Noise in every byte: neither codec shrinks a chunk, so each is stored uncompressed.
  const int w = 64, h = 20;
  std::mt19937 random(3);
  std::vector<float> noise(static_cast<std::size_t>(w * h));
  for (float& v : noise) {
    std::uint32_t bits = static_cast<std::uint32_t>(random());
    if ((bits & 0x7f800000u) == 0x7f800000u) bits ^= 0x40000000u;  // no infinities or NaNs
    std::memcpy(&v, &bits, 4);
  }
  for (int level : {1, 6}) {
    for (ExrCompression compression : {ExrCompression::zip, ExrCompression::rle}) {
      const auto path = scratch_path("exr_noise.exr");
      write_exr(path, w, h, {{"Y", noise.data()}}, ExrOptions{2, level, compression});
      EXPECT_GT(std::filesystem::file_size(path), noise.size() * 4);
      expect_reads_back(path, w, h, {{"Y", noise.data()}});
      std::remove(path.c_str());
    }
  }
}

TEST(ExrWriter, AFailedWriteLeavesNoFileAndNamesThePath) {
  EXPECT_THROW(write_exr("/tmp/x.exr", 4, 4, {{"Y", nullptr}}), InvalidInput);
  const std::vector<float> values(16, 1.f);
  EXPECT_THROW(write_exr(scratch_path("x.exr"), 4, 4, {{"Y", values.data()}}, ExrOptions{1, 0}), InvalidInput);
  try {
    write_exr("/nonexistent-dir/y.exr", 4, 4, {{"Y", values.data()}});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '/nonexistent-dir/y.exr'"), std::string::npos) << e.what();
  }
  // A channel name OpenEXR refuses (over 255 bytes) fails inside OpenEXR; no partial file remains.
  const auto path = scratch_path("exr_long_name.exr");
  EXPECT_THROW(write_exr(path, 4, 4, {{std::string(300, 'n'), values.data()}}), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
  // Names past 31 bytes are allowed, as OpenEXR's long-names flag allows.
  write_exr(path, 4, 4, {{std::string(40, 'n'), values.data()}});
  expect_reads_back(path, 4, 4, {{std::string(40, 'n'), values.data()}});
  std::remove(path.c_str());
}

}  // namespace
}  // namespace corrode
