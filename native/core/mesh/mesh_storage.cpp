#include "core/mesh/mesh_storage.h"

#include <new>

#include "core/util/large_buffer.h"

namespace corrode {

MeshStorage::MeshStorage(std::size_t bytes) : bytes_(bytes) {
  if (bytes >= kHugeFrom) {
    block_ = static_cast<std::byte*>(large_buffer::map(bytes));
    mapped_ = block_ != nullptr;
  }
  if (!block_ && bytes > 0)
    block_ = static_cast<std::byte*>(::operator new(bytes, std::align_val_t{kAlign}));
}

MeshStorage::~MeshStorage() {
  if (!block_) return;
  if (mapped_)
    large_buffer::unmap(block_, bytes_);
  else
    ::operator delete(block_, std::align_val_t{kAlign});
}

}  // namespace corrode
