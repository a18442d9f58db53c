#include "slam/core/epc.h"

namespace tagfleet::slam {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::optional<Epc> Epc::Parse(std::string_view text) {
  if (text.size() != kHexDigits) return std::nullopt;
  Epc epc;
  for (int i = 0; i < 12; ++i) {
    const int hi = HexValue(text[2 * i]);
    const int lo = HexValue(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    epc.bytes_[i] = static_cast<uint8_t>(hi << 4 | lo);
  }
  return epc;
}

std::string Epc::ToString() const {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out(kHexDigits, '0');
  for (int i = 0; i < 12; ++i) {
    out[2 * i] = kDigits[bytes_[i] >> 4];
    out[2 * i + 1] = kDigits[bytes_[i] & 0xF];
  }
  return out;
}

size_t EpcHash::operator()(const Epc& e) const noexcept {
  // FNV-1a over the 12 bytes.
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : e.bytes()) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return static_cast<size_t>(h);
}

}  // namespace tagfleet::slam
