#include "services/inventory/page_token.h"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <initializer_list>

namespace tagfleet::inventory {
namespace {

// Longest token: three 16-digit fields and two dots.
constexpr size_t kMaxTokenChars = 3 * 16 + 2;

bool ParseHexField(std::string_view text, uint64_t* value) {
  if (text.empty() || text.size() > 16) return false;
  for (char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value, 16);
  return ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::string EncodePageToken(const PageToken& token) {
  return fmt::format("{:x}.{:x}.{:x}", token.generation, token.offset, token.query_fingerprint);
}

StatusOr<PageToken> DecodePageToken(std::string_view text) {
  const Status malformed = InvalidArgumentError(
      "malformed page_token: pass the next_page_token of the previous page unchanged");
  if (text.size() > kMaxTokenChars) return malformed;
  const size_t dot1 = text.find('.');
  const size_t dot2 = dot1 == std::string_view::npos ? dot1 : text.find('.', dot1 + 1);
  if (dot2 == std::string_view::npos) return malformed;
  PageToken token;
  if (!ParseHexField(text.substr(0, dot1), &token.generation) ||
      !ParseHexField(text.substr(dot1 + 1, dot2 - dot1 - 1), &token.offset) ||
      !ParseHexField(text.substr(dot2 + 1), &token.query_fingerprint)) {
    return malformed;
  }
  return token;
}

uint64_t QueryFingerprint(const transport::InventoryRequestMsg& r) {
  // FNV-1a over the kind and the bit patterns of the query's numbers.
  uint64_t h = 0xcbf29ce484222325ull;
  const auto mix = [&h](uint64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= (v >> (8 * i)) & 0xff;
      h *= 0x100000001b3ull;
    }
  };
  mix(static_cast<uint64_t>(r.kind));
  for (double v : {r.x_m, r.y_m, r.radius_m, r.x0_m, r.y0_m, r.x1_m, r.y1_m}) {
    mix(std::bit_cast<uint64_t>(v));
  }
  // Only when set, so that an unfiltered listing keeps the fingerprint it had before the filter.
  if (r.state_mask != 0) mix(r.state_mask);
  // A changes query's filter; not after_seq, which moves from page to page.
  if (r.kind == transport::QueryKind::kChanges) {
    mix(std::bit_cast<uint64_t>(r.since_s));
    mix(r.change_kind_mask);
  }
  return h;
}

}  // namespace tagfleet::inventory
