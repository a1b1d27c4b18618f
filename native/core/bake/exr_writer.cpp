#include "core/bake/exr_writer.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <Imath/half.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <mutex>
#include <set>
#include <stdexcept>

#include "core/util/errors.h"
#include "core/util/large_buffer.h"

namespace corrode {

namespace {

// OpenEXR compresses on one process-wide pool: grow it to what this call may use, never shrink
// it (a host such as Blender sized it for its own use).
void ensure_exr_threads(int threads) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (Imf::globalThreadCount() < threads) Imf::setGlobalThreadCount(threads);
}

}  // namespace

void write_exr(const std::string& path, int width, int height, const std::vector<ExrChannel>& channels,
               const ExrOptions& options) {
  if (width < 1 || height < 1 || channels.empty()) throw InvalidInput("write_exr: the image is empty");
  std::set<std::string> names;
  for (const ExrChannel& c : channels) {
    if (!c.values) throw InvalidInput("write_exr: channel '" + c.name + "' has no values");
    if (c.name.empty() || !names.insert(c.name).second)
      throw InvalidInput("write_exr: channel names must be non-empty and distinct ('" + c.name + "')");
  }
  if (options.zip_level < 1 || options.zip_level > 9) throw InvalidInput("write_exr: zip level must be in [1, 9]");
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  ensure_exr_threads(threads);
  const std::size_t w = static_cast<std::size_t>(width);
  try {
    Imf::Header header(width, height);
    header.compression() = options.compression == ExrCompression::rle ? Imf::RLE_COMPRESSION : Imf::ZIP_COMPRESSION;
    header.zipCompressionLevel() = options.zip_level;
    for (const ExrChannel& c : channels) header.channels().insert(c.name, Imf::Channel(c.half ? Imf::HALF : Imf::FLOAT));
    Imf::OutputFile file(path.c_str(), header, threads);
    // Blocks of scanlines (a multiple of ZIP's 16), each copied bottom-up into a small buffer in
    // parallel (and turned into half floats there: OpenEXR writes a channel from its own pixel type only).
    // One block for every channel's lines: a large one comes on huge pages and, within a bake,
    // back from the file before (large_buffer::ReuseScope).
    const int block = 256;
    std::vector<char*> buffers(channels.size());
    std::size_t block_bytes = 0;
    for (const ExrChannel& c : channels) block_bytes += (c.half ? sizeof(Imath::half) : sizeof(float)) * w * static_cast<std::size_t>(block);
    LargeVector<char> line_block(block_bytes);
    for (std::size_t c = 0, at = 0; c < channels.size(); ++c) {
      buffers[c] = line_block.data() + at;
      at += (channels[c].half ? sizeof(Imath::half) : sizeof(float)) * w * static_cast<std::size_t>(block);
    }
    for (int first = 0; first < height; first += block) {
      const int lines = std::min(block, height - first);
      tbb::parallel_for(0, lines, [&](int k) {
        for (std::size_t c = 0; c < channels.size(); ++c) {
          const float* source = channels[c].values + static_cast<std::size_t>(height - 1 - (first + k)) * w;
          const std::size_t size = channels[c].half ? sizeof(Imath::half) : sizeof(float);
          char* target = buffers[c] + static_cast<std::size_t>(k) * w * size;
          if (channels[c].half) {
            auto* out = reinterpret_cast<Imath::half*>(target);
            for (std::size_t x = 0; x < w; ++x) out[x] = Imath::half(source[x]);
          } else {
            std::copy_n(source, w, reinterpret_cast<float*>(target));
          }
        }
      });
      Imf::FrameBuffer frame;
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const std::size_t size = channels[c].half ? sizeof(Imath::half) : sizeof(float);
        // OpenEXR addresses scanline y at base + y * yStride: shift the base by the block's first line.
        const std::size_t stride = size * w;
        char* base = buffers[c] - static_cast<std::ptrdiff_t>(first) * static_cast<std::ptrdiff_t>(stride);
        frame.insert(channels[c].name, Imf::Slice(channels[c].half ? Imf::HALF : Imf::FLOAT, base, size, stride));
      }
      file.setFrameBuffer(frame);
      file.writePixels(lines);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
}

void write_exr(const std::string& path, const TexelImage& image, const ExrOptions& options) {
  if (image.width < 1 || image.height < 1 || image.channels.empty())
    throw InvalidInput("write_exr: the image is empty");
  if (image.channel_names.size() != image.channels.size())
    throw InvalidInput("write_exr: one name per channel is needed");
  const std::size_t texels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  std::vector<ExrChannel> channels;
  for (std::size_t c = 0; c < image.channels.size(); ++c) {
    if (image.channels[c].size() != texels) throw InvalidInput("write_exr: a channel has the wrong number of texels");
    channels.push_back({image.channel_names[c], image.channels[c].data()});
  }
  write_exr(path, image.width, image.height, channels, options);
}

}  // namespace corrode
