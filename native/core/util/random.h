// Counter-based random numbers: a value is a hash of (seed, stream, index), so every vertex or
// sample draws the same numbers whatever the thread count or visiting order.
// std:: distributions are avoided on purpose: their output differs between standard libraries.
#pragma once

#include <cstdint>

namespace corrode {

// SplitMix64 finaliser (Steele et al. 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A stream's key, for drawing hash_combine(seed, stream, index) at many indices with one mix
// each: stream_hash(stream_key(seed, stream), index) == hash_combine(seed, stream, index).
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed) ^ stream);
}
constexpr std::uint64_t stream_hash(std::uint64_t key, std::uint64_t index) { return mix64(key ^ index); }

constexpr std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  return stream_hash(stream_key(seed, stream), index);
}

// Uniform double in [0, 1) with 53 random bits.
constexpr double to_unit_double(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * (1.0 / 9007199254740992.0);
}

// A small sequential generator for loops that need many numbers from one (seed, stream, index).
__extension__ using uint128 = unsigned __int128;  // GCC/Clang builtin, for the multiply-shift below

class Random {
 public:
  constexpr Random(std::uint64_t seed, std::uint64_t stream, std::uint64_t index = 0)
      : state_(hash_combine(seed, stream, index)) {}
  constexpr std::uint64_t next_bits() { return mix64(state_ += 0x9e3779b97f4a7c15ull); }
  constexpr double uniform() { return to_unit_double(next_bits()); }  // [0, 1)
  // Moves on as `draws` calls of next_bits() would (SplitMix64's state is a counter).
  constexpr void skip(std::uint64_t draws) { state_ += draws * 0x9e3779b97f4a7c15ull; }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, bias below 2^-32 for n < 2^32).
  constexpr std::uint64_t below(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<uint128>(next_bits()) * n) >> 64);
  }

 private:
  std::uint64_t state_;
};

}  // namespace corrode
