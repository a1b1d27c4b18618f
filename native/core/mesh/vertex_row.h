// One float per vertex (a field, a tendency factor, a tendency): never zero-filled, and on huge
// pages once it is large (large_buffer.h), since every stage writes all of its rows afresh.
#pragma once

#include "core/util/large_buffer.h"

namespace corrode {

using VertexRow = LargeVector<float>;

}  // namespace corrode
