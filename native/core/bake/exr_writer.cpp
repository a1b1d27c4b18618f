#include "core/bake/exr_writer.h"

#include <openexr.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "core/bake/exr_chunk.h"
#include "core/util/errors.h"

namespace corrode {

namespace {

// What OpenEXRCore last reported on this thread. It reports a failure through a callback, on
// the thread of the call that failed and while holding the context's lock (so the callback
// cannot ask the context for its user data).
thread_local std::string t_last_error;

void keep_error(exr_const_context_t, exr_result_t code, const char* message) {
  t_last_error = message ? message : exr_get_error_code_as_string(code);
}

// An OpenEXRCore write context, finished on every path; a file not completed is removed.
class ExrFile {
 public:
  explicit ExrFile(const std::string& path) : path_(path) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = &keep_error;
    t_last_error.clear();
    check(exr_start_write(&context_, path.c_str(), EXR_WRITE_FILE_DIRECTLY, &init));
  }
  ExrFile(const ExrFile&) = delete;
  ExrFile& operator=(const ExrFile&) = delete;
  ~ExrFile() {
    if (context_) exr_finish(&context_);
    if (!complete_) std::remove(path_.c_str());
    t_last_error.clear();
  }

  exr_context_t get() const { return context_; }
  // Throws with OpenEXR's own words for a failed call (the caller adds the path).
  void check(exr_result_t result) const {
    std::string message;
    message.swap(t_last_error);
    if (result == EXR_ERR_SUCCESS) return;
    throw std::runtime_error(message.empty() ? std::string(exr_get_error_code_as_string(result)) : message);
  }
  // After the last chunk: exr_finish writes nothing more but closes the file.
  void finish() {
    check(exr_finish(&context_));
    complete_ = true;
  }

 private:
  std::string path_;
  exr_context_t context_ = nullptr;
  bool complete_ = false;
};

// The header: one scanline part, the data and display windows (0, 0)..(width - 1, height - 1),
// the channels (OpenEXRCore sorts its channel list by name, as the layout expects).
void write_header(ExrFile& file, const ExrChunkLayout& layout, ExrCompression compression) {
  const exr_context_t context = file.get();
  int part = 0;
  file.check(exr_add_part(context, nullptr, EXR_STORAGE_SCANLINE, &part));
  const exr_compression_t type = compression == ExrCompression::zip ? EXR_COMPRESSION_ZIP : EXR_COMPRESSION_RLE;
  file.check(exr_initialize_required_attr_simple(context, part, layout.width, layout.height, type));
  // Names past 31 bytes need the long-names flag, as OpenEXR's C++ writer sets it.
  for (const ExrChannel* c : layout.channels)
    if (c->name.size() > 31) file.check(exr_set_longname_support(context, 1));
  for (const ExrChannel* c : layout.channels) {
    // pLinear 0, as OpenEXR's C++ writer leaves it (a hint to lossy codecs only).
    const int added = exr_add_channel(context, part, c->name.c_str(), c->half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT,
                                      EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    file.check(static_cast<exr_result_t>(added));
  }
  const exr_attr_chlist_t* list = nullptr;
  file.check(exr_get_channels(context, part, &list));
  if (static_cast<std::size_t>(list->num_channels) != layout.channels.size())
    throw std::logic_error("write_exr: OpenEXR lists another number of channels");
  for (int k = 0; k < list->num_channels; ++k)
    if (layout.channels[static_cast<std::size_t>(k)]->name != list->entries[k].name.str)
      throw std::logic_error("write_exr: OpenEXR's channel order differs from the layout's");
  file.check(exr_write_header(context));
}

// A chunk in flight between the pipeline's stages: its own buffers, reused by the chunk that
// takes its place.
struct ChunkSlot {
  int chunk = 0;
  std::vector<unsigned char> raw, packed;
  std::span<const unsigned char> stored;
};

// The file, its chunks laid out and packed in parallel and written in order by one stage as they
// come (OpenEXR wants a scanline file's chunks in increasing y).
void write_chunks(const std::string& path, const ExrChunkLayout& layout, const ExrOptions& options, int threads) {
  ExrFile file(path);
  write_header(file, layout, options.compression);
  // At most `tokens` chunks are in flight and the last stage takes them in order, so chunk c has
  // left before chunk c + tokens enters: c's slot serves c + tokens. A chunk's bytes depend on
  // it alone, not on the number of threads.
  const int chunk_count = layout.chunk_count();
  const std::size_t tokens = 2 * static_cast<std::size_t>(threads);
  std::vector<ChunkSlot> slots(tokens);
  int next = 0;
  using tbb::filter_mode;
  const auto take = tbb::make_filter<void, ChunkSlot*>(filter_mode::serial_in_order, [&](tbb::flow_control& control) {
    if (next == chunk_count) {
      control.stop();
      return static_cast<ChunkSlot*>(nullptr);
    }
    ChunkSlot* slot = &slots[static_cast<std::size_t>(next) % tokens];
    slot->chunk = next++;
    return slot;
  });
  const auto pack = tbb::make_filter<ChunkSlot*, ChunkSlot*>(filter_mode::parallel, [&](ChunkSlot* slot) {
    const std::size_t size = layout.chunk_bytes(slot->chunk);
    unsigned char* const raw = grown(slot->raw, size);
    lay_out_exr_chunk(layout, slot->chunk, raw);
    slot->stored = encode_exr_chunk(options.compression, options.zip_level, raw, size, slot->packed);
    return slot;
  });
  const auto store = tbb::make_filter<ChunkSlot*, void>(filter_mode::serial_in_order, [&](ChunkSlot* slot) {
    const int y = slot->chunk * layout.lines_per_chunk;
    file.check(exr_write_scanline_chunk(file.get(), 0, y, slot->stored.data(), slot->stored.size()));
  });
  tbb::task_arena arena(threads);
  arena.execute([&] { tbb::parallel_pipeline(tokens, take & pack & store); });
  file.finish();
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

  ExrChunkLayout layout{width, height, exr_lines_per_chunk(options.compression), {}};
  for (const ExrChannel& c : channels) layout.channels.push_back(&c);
  std::sort(layout.channels.begin(), layout.channels.end(),
            [](const ExrChannel* a, const ExrChannel* b) { return a->name < b->name; });

  try {
    write_chunks(path, layout, options, threads);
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
