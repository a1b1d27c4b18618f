// Gives a container's memory back now (clear() and shrink_to_fit() may keep it): for buffers of
// millions of elements whose work is done while the stage that made them goes on.
#pragma once

#include <utility>

namespace corrode {

template <class Container>
void release_storage(Container& c) {
  Container().swap(c);
}

}  // namespace corrode
