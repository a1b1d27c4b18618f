#include "core/bake/deflate_piece.h"

#include <isa-l/igzip_lib.h>
#include <zlib.h>

#include <algorithm>
#include <new>
#include <stdexcept>

namespace corrode {

namespace {

// ISA-L's AVX2 and AVX-512 kernels (igzip, adler32) return with the upper halves of the vector
// registers in use, and until they are cleared every SSE instruction this thread runs afterwards
// pays for it: the bake's normal map and PNG rows took 2.5 times as long after the first file.
// Cleared on the way out of deflate_piece, exceptions included.
struct ClearUpperVectorState {
  ClearUpperVectorState() = default;
  ClearUpperVectorState(const ClearUpperVectorState&) = delete;
  ClearUpperVectorState& operator=(const ClearUpperVectorState&) = delete;
  ~ClearUpperVectorState() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    if (__builtin_cpu_supports("avx")) asm volatile("vzeroupper" ::: "memory");
#endif
  }
};

// igzip's working memory for a level, kept by each thread for the next piece.
std::vector<unsigned char>& igzip_level_buffer(int level) {
  static constexpr std::size_t kSizes[] = {ISAL_DEF_LVL0_DEFAULT, ISAL_DEF_LVL1_DEFAULT, ISAL_DEF_LVL2_DEFAULT,
                                           ISAL_DEF_LVL3_DEFAULT};
  thread_local std::vector<unsigned char> buffers[4];
  std::vector<unsigned char>& buffer = buffers[level];
  if (buffer.empty()) buffer.resize(kSizes[level]);
  return buffer;
}

// Output space for a piece, kept by each thread: the result is copied out at its exact size.
std::vector<unsigned char>& scratch_output(std::size_t size) {
  thread_local std::vector<unsigned char> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer;
}

void deflate_with_igzip(const unsigned char* data, std::size_t size, bool last, int level, DeflatedPiece& out) {
  // Incompressible input grows by a stored block's header per 64 KiB at most.
  std::vector<unsigned char>& output = scratch_output(size + size / 1024 + 1024);
  std::vector<unsigned char>& level_buffer = igzip_level_buffer(level);
  // Zeroed too: what the thread's earlier pieces left in it (igzip's hash tables) must not reach
  // this piece's bytes, or they would depend on which thread took which piece.
  std::fill(level_buffer.begin(), level_buffer.end(), static_cast<unsigned char>(0));
  // Zeroed first: isal_deflate_stateless_init sets only some fields, and igzip reads others
  // (valgrind: "depends on uninitialised value" from this stack object). What an earlier call on
  // the thread had left there then changed the bytes of the next pieces.
  isal_zstream z{};
  isal_deflate_stateless_init(&z);
  z.next_in = const_cast<unsigned char*>(data);
  z.avail_in = static_cast<std::uint32_t>(size);
  z.next_out = output.data();
  z.avail_out = static_cast<std::uint32_t>(output.size());
  z.level = static_cast<std::uint32_t>(level);
  z.level_buf = level_buffer.data();
  z.level_buf_size = static_cast<std::uint32_t>(level_buffer.size());
  z.gzip_flag = IGZIP_DEFLATE;
  z.flush = FULL_FLUSH;  // byte-aligned at the end, no history carried to the next piece
  z.end_of_stream = last ? 1 : 0;
  if (isal_deflate_stateless(&z) != COMP_OK) throw std::runtime_error("deflate failed");
  out.bytes.assign(output.data(), output.data() + (output.size() - z.avail_out));
}

void deflate_with_zlib(const unsigned char* data, std::size_t size, bool last, int level, DeflatedPiece& out) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw std::bad_alloc();
  std::vector<unsigned char>& output = scratch_output(deflateBound(&z, static_cast<uLong>(size)) + 16);
  z.next_in = const_cast<unsigned char*>(data);
  z.avail_in = static_cast<uInt>(size);
  z.next_out = output.data();
  z.avail_out = static_cast<uInt>(output.size());
  // A sync flush ends on a byte boundary after an empty stored block; the next piece follows.
  const int status = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
  const bool done = last ? status == Z_STREAM_END : status == Z_OK && z.avail_in == 0;
  const std::size_t written = output.size() - z.avail_out;
  deflateEnd(&z);
  if (!done) throw std::runtime_error("deflate failed");
  out.bytes.assign(output.data(), output.data() + written);
}

}  // namespace

void deflate_piece(const unsigned char* data, std::size_t size, bool last, int level, DeflatedPiece& out) {
  if (level < 0 || level > 9) throw std::invalid_argument("deflate level must be in [0, 9]");
  if (size > (std::size_t{1} << 30)) throw std::invalid_argument("deflate piece larger than 1 GiB");
  const ClearUpperVectorState clear_on_return;
  out.raw_bytes = size;
  out.adler = isal_adler32(1, data, size);
  if (level >= 1 && level <= 3)
    deflate_with_igzip(data, size, last, level, out);
  else
    deflate_with_zlib(data, size, last, level, out);
}

std::uint32_t combine_adler(std::uint32_t first, std::uint32_t second, std::size_t second_size) {
  return static_cast<std::uint32_t>(adler32_combine(first, second, static_cast<z_off_t>(second_size)));
}

}  // namespace corrode
