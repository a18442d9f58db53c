#ifndef TAGFLEET_FINGERPRINT_DB_BYTE_ARENA_H_
#define TAGFLEET_FINGERPRINT_DB_BYTE_ARENA_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace tagfleet::db {

// Append-only storage for variable-length encoded entries, in fixed blocks so that growth never
// copies old data and wastes at most one partly filled block (a single std::vector would double
// and, at a million entries, hold up to twice the bytes it needs).
class ByteArena {
 public:
  static constexpr size_t kBlockBytes = size_t{1} << 20;

  // Where an entry starts: block index in the high 32 bits, offset in the low 32.
  using Ref = uint64_t;

  Ref Append(std::span<const uint8_t> bytes);
  const uint8_t* At(Ref ref) const {
    return blocks_[ref >> 32].data.get() + static_cast<uint32_t>(ref);
  }

  // Bytes held, including unused space at the end of each block.
  size_t capacity_bytes() const { return capacity_bytes_; }
  size_t used_bytes() const { return used_bytes_; }

 private:
  struct Block {
    std::unique_ptr<uint8_t[]> data;
    size_t size = 0;
    size_t capacity = 0;
  };
  std::vector<Block> blocks_;
  size_t capacity_bytes_ = 0;
  size_t used_bytes_ = 0;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_BYTE_ARENA_H_
