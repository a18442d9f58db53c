#ifndef TAGFLEET_FINGERPRINT_DB_VARINT_H_
#define TAGFLEET_FINGERPRINT_DB_VARINT_H_

#include <cstddef>
#include <cstdint>

// LEB128 varints for the in-memory arenas and posting lists: tags, deltas and counts are small, so
// most take one byte instead of four.
namespace tagfleet::db {

// Writes v at p (at most 10 bytes) and returns the number of bytes written.
inline size_t EncodeVarint(uint64_t v, uint8_t* p) {
  size_t n = 0;
  while (v >= 0x80) {
    p[n++] = static_cast<uint8_t>(v | 0x80);
    v >>= 7;
  }
  p[n++] = static_cast<uint8_t>(v);
  return n;
}

inline size_t VarintSize(uint64_t v) {
  size_t n = 1;
  while (v >= 0x80) {
    v >>= 7;
    ++n;
  }
  return n;
}

// Reads one varint at p and advances p. The arenas are written by EncodeVarint only, so the input
// is trusted: no bounds check.
inline uint64_t ReadVarint(const uint8_t*& p) {
  uint64_t v = *p & 0x7F;
  if (*p++ < 0x80) return v;
  int shift = 7;
  while (true) {
    const uint8_t b = *p++;
    v |= static_cast<uint64_t>(b & 0x7F) << shift;
    if (b < 0x80) return v;
    shift += 7;
  }
}

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_VARINT_H_
