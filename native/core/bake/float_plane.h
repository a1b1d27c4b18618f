// FloatPlane: one map's values, width * height floats, allocated without zero-filling and, when
// large, on transparent huge pages (core/util/large_buffer.h). The stage that makes a plane
// writes every texel of it in parallel.
#pragma once

#include "core/util/large_buffer.h"

namespace corrode {

using FloatPlane = LargeVector<float>;

}  // namespace corrode
