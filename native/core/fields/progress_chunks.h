// How many chunks a field stage's parallel_for_reporting gets: each chunk ends in a join of all
// threads, so a chunk should hold enough vertices that the join is lost in its work (small meshes
// would otherwise pay 64 joins for a few milliseconds of work).
#pragma once

#include <algorithm>
#include <cstddef>

namespace corrode {

// Up to 64 chunks (progress and cancellation between them), each of at least `min_vertices`.
inline std::size_t progress_chunks(std::size_t vertices, std::size_t min_vertices) {
  return std::clamp<std::size_t>(vertices / min_vertices, 1, 64);
}

// Minimum vertices per chunk by the cost of one vertex. Noise or a one-ring take well under a
// microsecond. A few dozen rays take some microseconds, but a join also waits for the slowest
// thread's last block of vertices (their rays vary), so ray stages want few chunks too: 8k
// vertices keep the wait near 1% while a 1M-triangle mesh still reports 60 times.
inline constexpr std::size_t kCheapVerticesPerChunk = 16384;
inline constexpr std::size_t kRayVerticesPerChunk = 8192;

}  // namespace corrode
