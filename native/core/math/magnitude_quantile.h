// The k-th smallest magnitude |x| of a row of floats, the value std::nth_element gives on a copy
// of the magnitudes, without the copy: the tendencies' robust scales (the 95th percentile of
// |curvature|) took a serial selection over a fresh copy each, some 30 % of the 1M torus's
// tendencies.
#pragma once

#include <cstddef>
#include <span>

namespace corrode {

// k counts from 0 and must be below values.size(). NaN ranks above +inf.
float kth_smallest_magnitude(std::span<const float> values, std::size_t k);

}  // namespace corrode
