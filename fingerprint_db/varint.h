#ifndef TAGFLEET_FINGERPRINT_DB_VARINT_H_
#define TAGFLEET_FINGERPRINT_DB_VARINT_H_

#include <cstdint>
#include <vector>

// LEB128 varints for the in-memory arenas and posting lists: tags, deltas and counts are small, so
// most take one byte instead of four.
namespace tagfleet::db {

inline void AppendVarint(uint64_t v, std::vector<uint8_t>& out) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

// Reads one varint at p and advances p. The arenas are written by AppendVarint only, so the input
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
