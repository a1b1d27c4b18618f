// Raw deflate data (RFC 1951) for one piece of a longer stream, made on its own so that the
// pieces of a file can be deflated in parallel and written one after the other: each piece
// starts with an empty dictionary and ends byte-aligned on a block boundary (the last one with
// the final block), and its Adler-32 is kept so the zlib trailer of the whole can be combined.
//
// Levels 1 to 3 use ISA-L's igzip (several times zlib's speed at its level 1, files as small);
// 0 stores the bytes and 4 to 9 are zlib's levels, for the smallest files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace corrode {

struct DeflatedPiece {
  std::vector<unsigned char> bytes;
  std::uint32_t adler = 1;  // of the uncompressed piece
  std::size_t raw_bytes = 0;
};

// Throws std::invalid_argument for a level outside [0, 9].
void deflate_piece(const unsigned char* data, std::size_t size, bool last, int level, DeflatedPiece& out);

// The Adler-32 of two pieces one after the other.
std::uint32_t combine_adler(std::uint32_t first, std::uint32_t second, std::size_t second_size);

}  // namespace corrode
