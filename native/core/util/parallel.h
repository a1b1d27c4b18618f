// parallel_for_reporting: a TBB parallel loop cut into a few dozen chunks, with progress reported
// (and cancellation checked) between chunks on the calling thread. Each index is computed by a
// pure function of its inputs, so results do not depend on the number of threads.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>

#include "core/util/progress.h"

namespace corrode {

// Calls body(begin, end) on ranges of about `grain` elements that cover [0, count) once, in
// parallel, without progress: for passes too quick to report on (a mesh's derived arrays, a
// field's conversion). Each element computed alone, the split changes no result.
template <class Body>
void parallel_blocks(std::size_t count, std::size_t grain, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Calls range_body(begin, end) on consecutive ranges that cover [0, count) once, in parallel,
// reporting through span after each chunk. For bodies with scratch space to set up once per
// range rather than once per index.
template <class RangeBody>
void parallel_ranges_reporting(std::size_t count, Progress::Span span, RangeBody&& range_body,
                               std::size_t chunks = 64) {
  span.report(0.0);
  if (count == 0) {
    span.report(1.0);
    return;
  }
  const std::size_t chunk = std::max<std::size_t>(1, (count + chunks - 1) / chunks);
  for (std::size_t start = 0; start < count; start += chunk) {
    const std::size_t stop = std::min(count, start + chunk);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(start, stop),
                      [&](const tbb::blocked_range<std::size_t>& r) { range_body(r.begin(), r.end()); });
    span.report(static_cast<double>(stop) / static_cast<double>(count));
  }
}

// Calls body(i) for every i in [0, count), in parallel, reporting through span after each chunk.
template <class Body>
void parallel_for_reporting(std::size_t count, Progress::Span span, Body&& body,
                            std::size_t chunks = 64) {
  parallel_ranges_reporting(
      count, span,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i != end; ++i) body(i);
      },
      chunks);
}

}  // namespace corrode
