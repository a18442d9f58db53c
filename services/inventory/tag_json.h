#ifndef TAGFLEET_SERVICES_INVENTORY_TAG_JSON_H_
#define TAGFLEET_SERVICES_INVENTORY_TAG_JSON_H_

#include <nlohmann/json.hpp>
#include <string_view>

#include "transport/messages.h"

// The JSON documents of inventory answers, shared by `tagfleet query --json` and the HTTP API
// (docs/inventory.md, docs/http-api.md), so that both print the same bytes for the same answer.
namespace tagfleet::inventory {

// What was asked: {"kind", and "epc" (where, as typed), or the centre, radius and limit (near),
// or the corners and limit (box), and "state" (the filter as StateFilterText) when one is set;
// changes: since_s, limit, and change_kind (ChangeKindFilterText) and after_seq when set}.
nlohmann::json QueryJson(const transport::InventoryRequestMsg& request, std::string_view epc_text);

// One tag: epc, x_m, y_m, cov_xx_m2, cov_xy_m2, cov_yy_m2, radius95_m, n_reads, last_seen_s,
// last_robot, map_version, state (a slam::TagStateName) and, for near and box, distance_m from
// the centre or box centre.
nlohmann::json ResultJson(const transport::TagMapEntryMsg& entry,
                          const transport::InventoryRequestMsg& request);

// One tag change: seq, epc, kind (a slam::TagChangeKindName), detected_s, change_s,
// map_version, and old_x_m, old_y_m / new_x_m, new_y_m when the kind carries them.
nlohmann::json ChangeJson(const transport::TagChangeMsg& change);

// The whole answer: query, status, message, map_version and results (tags, or for a changes
// query ChangeJson documents in seq order); `count` only when the status is ok.
nlohmann::json ReplyDocument(const nlohmann::json& query, const transport::InventoryReplyMsg& reply,
                             const transport::InventoryRequestMsg& request);

// A failure before any service answered (no map_version): query, status, message, results [].
nlohmann::json FailureDocument(const nlohmann::json& query, std::string_view status,
                               std::string_view message);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_TAG_JSON_H_
