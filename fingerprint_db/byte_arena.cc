#include "fingerprint_db/byte_arena.h"

#include <algorithm>
#include <cstring>

namespace tagfleet::db {

ByteArena::Ref ByteArena::Append(std::span<const uint8_t> bytes) {
  if (blocks_.empty() || blocks_.back().capacity - blocks_.back().size < bytes.size()) {
    // An entry larger than a block gets a block of its own size.
    const size_t capacity = std::max(kBlockBytes, bytes.size());
    blocks_.push_back(Block{std::make_unique<uint8_t[]>(capacity), 0, capacity});
    capacity_bytes_ += capacity;
  }
  Block& b = blocks_.back();
  const Ref ref = (static_cast<uint64_t>(blocks_.size() - 1) << 32) | b.size;
  if (!bytes.empty()) std::memcpy(b.data.get() + b.size, bytes.data(), bytes.size());
  b.size += bytes.size();
  used_bytes_ += bytes.size();
  return ref;
}

}  // namespace tagfleet::db
