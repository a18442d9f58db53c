#ifndef TAGFLEET_SERVICES_INVENTORY_CHANGE_QUERY_H_
#define TAGFLEET_SERVICES_INVENTORY_CHANGE_QUERY_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"
#include "services/inventory/change_log.h"
#include "services/inventory/query_engine.h"
#include "transport/messages.h"

// The `changes` query (transport::QueryKind::kChanges) as pure logic, like query_engine.h for
// the tag queries: validation with messages for the person who asked, and the answer from a
// ChangeLog.
namespace tagfleet::inventory {

// A change kind filter as a person types it: kind names (slam/core/tag_change.h) separated by
// commas, e.g. "missing" or "moved,appeared"; the InventoryRequestMsg::change_kind_mask.
//   kInvalidArgument  "change kind filter '…': …" naming the word and the accepted names
[[nodiscard]] StatusOr<uint32_t> ParseChangeKindFilter(std::string_view text);
// The names of the kinds in `mask`, in TagChangeKind order ("moved,missing"); "" for 0.
std::string ChangeKindFilterText(uint32_t mask);

// The fields of a kChanges request (since_s, change_kind_mask; no state filter), for
// ValidateRequest. kInvalidArgument naming the field, the value and the rule.
[[nodiscard]] Status ValidateChangesRequest(const transport::InventoryRequestMsg& request);

// The reply to a kChanges request from `log`: client and request id copied, map_version the
// log's (that of its newest change).
//   kOk               the changes with detected_s >= since_s of the kinds in change_kind_mask and
//                     seq > after_seq, in seq order, at most request.limit; when more matched,
//                     `message` says how many and after which seq to continue. An empty log
//                     answers kOk with no changes: no change has been detected.
//   kInvalidArgument  ValidateRequest's message
// *matched (if given) receives how many matched without the limit.
transport::InventoryReplyMsg AnswerChanges(const ChangeLog& log,
                                           const transport::InventoryRequestMsg& request,
                                           const QueryLimits& limits, size_t* matched = nullptr);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_CHANGE_QUERY_H_
