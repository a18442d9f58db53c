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

// Reads one varint at p and advances p. The arenas are written by EncodeVarint only, and posting
// lists from a snapshot pass ValidPostingList first, so the input is trusted: no bounds check.
// Anything read from a file goes through ReadVarintBounded.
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

// Reads one varint of at most 32 bits from [p, end) and advances p. False, with p unspecified, if
// the bytes end first or the value does not fit 32 bits.
inline bool ReadVarint32Bounded(const uint8_t*& p, const uint8_t* end, uint32_t* out) {
  uint64_t v = 0;
  for (int shift = 0; shift < 35; shift += 7) {
    if (p >= end) return false;
    const uint8_t b = *p++;
    v |= static_cast<uint64_t>(b & 0x7F) << shift;
    if (b < 0x80) {
      if (v > UINT32_MAX) return false;
      *out = static_cast<uint32_t>(v);
      return true;
    }
  }
  return false;
}

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_VARINT_H_
