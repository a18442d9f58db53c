#include "services/inventory/tag_json.h"

#include <cmath>

#include "services/inventory/change_query.h"
#include "services/inventory/query_engine.h"
#include "slam/core/tag_change.h"
#include "slam/core/tag_state.h"

namespace tagfleet::inventory {
namespace {

using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagMapEntryMsg;

}  // namespace

nlohmann::json QueryJson(const InventoryRequestMsg& r, std::string_view epc_text) {
  nlohmann::json q = {{"kind", QueryKindName(r.kind)}};
  switch (r.kind) {
    case QueryKind::kWhere:
      q["epc"] = epc_text;
      break;
    case QueryKind::kNear:
      q["x_m"] = r.x_m;
      q["y_m"] = r.y_m;
      q["radius_m"] = r.radius_m;
      q["limit"] = r.limit;
      break;
    case QueryKind::kBox:
      q["x0_m"] = r.x0_m;
      q["y0_m"] = r.y0_m;
      q["x1_m"] = r.x1_m;
      q["y1_m"] = r.y1_m;
      q["limit"] = r.limit;
      break;
    case QueryKind::kChanges:
      q["since_s"] = r.since_s;
      if (r.change_kind_mask != 0) q["change_kind"] = ChangeKindFilterText(r.change_kind_mask);
      if (r.after_seq != 0) q["after_seq"] = r.after_seq;
      q["limit"] = r.limit;
      break;
  }
  if (r.state_mask != 0) q["state"] = StateFilterText(r.state_mask);
  return q;
}

nlohmann::json ResultJson(const TagMapEntryMsg& e, const InventoryRequestMsg& r) {
  nlohmann::json j = {{"epc", e.epc.ToString()},
                      {"x_m", e.x_m},
                      {"y_m", e.y_m},
                      {"cov_xx_m2", e.cov_xx_m2},
                      {"cov_xy_m2", e.cov_xy_m2},
                      {"cov_yy_m2", e.cov_yy_m2},
                      {"radius95_m", Radius95M(e)},
                      {"n_reads", e.n_reads},
                      {"last_seen_s", e.last_seen_s},
                      {"last_robot", e.last_robot},
                      {"map_version", e.map_version},
                      {"state", slam::TagStateName(e.state)}};
  double ox = 0.0, oy = 0.0;
  if (DistanceOrigin(r, &ox, &oy)) j["distance_m"] = std::hypot(e.x_m - ox, e.y_m - oy);
  return j;
}

nlohmann::json ChangeJson(const transport::TagChangeMsg& c) {
  nlohmann::json j = {{"seq", c.seq},
                      {"epc", c.epc.ToString()},
                      {"kind", slam::TagChangeKindName(c.kind)},
                      {"detected_s", c.detected_s},
                      {"change_s", c.change_s},
                      {"map_version", c.map_version}};
  if (slam::HasOldPosition(c.kind)) {
    j["old_x_m"] = c.old_x_m;
    j["old_y_m"] = c.old_y_m;
  }
  if (slam::HasNewPosition(c.kind)) {
    j["new_x_m"] = c.new_x_m;
    j["new_y_m"] = c.new_y_m;
  }
  return j;
}

nlohmann::json ReplyDocument(const nlohmann::json& query, const InventoryReplyMsg& reply,
                             const InventoryRequestMsg& request) {
  if (reply.status != ReplyStatus::kOk) {
    return {{"query", query},
            {"status", ReplyStatusName(reply.status)},
            {"message", reply.message},
            {"map_version", reply.map_version},
            {"results", nlohmann::json::array()}};
  }
  nlohmann::json results = nlohmann::json::array();
  if (request.kind == QueryKind::kChanges) {
    for (const transport::TagChangeMsg& c : reply.changes) results.push_back(ChangeJson(c));
  } else {
    for (const TagMapEntryMsg& e : reply.results) results.push_back(ResultJson(e, request));
  }
  const size_t count = results.size();
  return {{"query", query},           {"status", "ok"},
          {"message", reply.message}, {"map_version", reply.map_version},
          {"count", count},           {"results", std::move(results)}};
}

nlohmann::json FailureDocument(const nlohmann::json& query, std::string_view status,
                               std::string_view message) {
  return {{"query", query},
          {"status", status},
          {"message", message},
          {"results", nlohmann::json::array()}};
}

}  // namespace tagfleet::inventory
