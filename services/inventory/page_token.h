#ifndef TAGFLEET_SERVICES_INVENTORY_PAGE_TOKEN_H_
#define TAGFLEET_SERVICES_INVENTORY_PAGE_TOKEN_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"
#include "transport/messages.h"

namespace tagfleet::inventory {

// Where the next page of a listing of the HTTP API starts. The token is stateless. Near and box:
// it names the store generation (TagStore::updates()) its first page was answered from, and is
// refused once the store changed, so that every page of one listing comes from one map
// (docs/http-api.md, "Paging"). Changes: the log only grows at the end of the seq order, so the
// token holds the seq the next page starts after (in `offset`) and generation 0.
struct PageToken {
  uint64_t generation = 0;
  uint64_t offset = 0;  // Rank of the next page's first result, from 0; changes: the last seq.
  uint64_t query_fingerprint = 0;  // QueryFingerprint of the query it continues.

  bool operator==(const PageToken&) const = default;
};

// "<generation>.<offset>.<fingerprint>" in lowercase hexadecimal.
std::string EncodePageToken(const PageToken& token);
//   kInvalidArgument  "malformed page_token ..."
[[nodiscard]] StatusOr<PageToken> DecodePageToken(std::string_view text);

// A hash of what a listing asks (kind, centre and radius, or corners, state filter; changes:
// since and kind filter; not the limit or after_seq, which may change from page to page).
uint64_t QueryFingerprint(const transport::InventoryRequestMsg& request);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_PAGE_TOKEN_H_
