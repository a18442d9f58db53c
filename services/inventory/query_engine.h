#ifndef TAGFLEET_SERVICES_INVENTORY_QUERY_ENGINE_H_
#define TAGFLEET_SERVICES_INVENTORY_QUERY_ENGINE_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "common/status.h"
#include "services/inventory/tag_store.h"
#include "slam/core/epc.h"
#include "slam/core/tag_state.h"
#include "transport/messages.h"

// The inventory's queries as pure logic: validation with messages meant for the person who asked,
// and the answers from a TagStore. The service and the client run the same validation, so a
// query is refused with the same words whether the client or the service catches it.
namespace tagfleet::inventory {

struct QueryLimits {
  // A near query's radius, m. Larger ones are a map dump in disguise; `box` tiles do that.
  double max_radius_m = 1000.0;
  // A box query's area, m² (1 km²).
  double max_box_area_m2 = 1.0e6;
  // Results per reply when the client does not say, and at most (the IDL bound of
  // InventoryReply.results).
  uint32_t default_limit = 100;
  uint32_t max_limit = 10000;
  // Query points farther from the map origin are refused (the transport's bound, m).
  double max_abs_coordinate_m = 1.0e6;
};

// What the transport itself requires of a request (it drops anything else unanswered): the
// client checks these before sending and leaves the service's own, configurable, radius and
// area limits to the service.
inline QueryLimits TransportQueryLimits() {
  QueryLimits limits;
  limits.max_radius_m = 2.0 * limits.max_abs_coordinate_m;
  limits.max_box_area_m2 = std::numeric_limits<double>::infinity();
  return limits;
}

// χ²(2 degrees of freedom) at 0.95: a 2-D Gaussian puts 95 % of its mass within this squared
// Mahalanobis distance of its mean.
inline constexpr double kChi2TwoDof95 = 5.991464547107979;

// The radius of the circle that holds the 95 % error ellipse of a 2×2 position covariance (m²):
// sqrt(χ²(2, 0.95) · λ_max). Conservative: the ellipse fits inside it in every direction. A true
// position farther than this from the estimate is outside the stated uncertainty.
double Radius95M(double cov_xx_m2, double cov_xy_m2, double cov_yy_m2);
inline double Radius95M(const transport::TagMapEntryMsg& e) {
  return Radius95M(e.cov_xx_m2, e.cov_xy_m2, e.cov_yy_m2);
}

// An EPC as a person types it: 24 hexadecimal digits, either case.
//   kInvalidArgument  "malformed EPC '…': …" saying what is wrong
[[nodiscard]] StatusOr<slam::Epc> ParseEpcText(std::string_view text);

// A state filter as a person types it: tag state names (slam/core/tag_state.h) separated by
// commas, e.g. "unplaced" or "moved,missing"; the InventoryRequestMsg::state_mask it selects.
//   kInvalidArgument  "state filter '…': …" naming the word that is not a state
[[nodiscard]] StatusOr<uint32_t> ParseStateFilter(std::string_view text);
// The names of the states in `state_mask`, in TagState order ("present,unplaced"); "" for 0.
std::string StateFilterText(uint32_t state_mask);
// Whether a tag in `state` passes `state_mask` (0 passes every state).
inline bool PassesStateFilter(uint32_t state_mask, slam::TagState state) {
  return state_mask == 0 || (state_mask & slam::TagStateBit(state)) != 0;
}

// Checks the fields of request.kind against `limits` (client id and request id are the
// transport's business). kInvalidArgument with a message that names the field, the value and
// the rule.
[[nodiscard]] Status ValidateRequest(const transport::InventoryRequestMsg& request,
                                     const QueryLimits& limits = {});

// The reply to `request` from `store`: client and request id copied, map_version the store's.
//   kOk               where: the tag; near: tags within the radius, nearest first; box: tags in
//                     the closed box, nearest its centre first; near and box only those that
//                     pass request.state_mask. Ties by EPC, so that every
//                     replica with the same map gives the same answer. At most request.limit
//                     results; when more matched, `message` says how many.
//   kNotFound         where: "tag … not seen"
//   kInvalidArgument  ValidateRequest's message
//   kUnavailable      the store is empty: no tag map has arrived yet
transport::InventoryReplyMsg Answer(const TagStore& store,
                                    const transport::InventoryRequestMsg& request,
                                    const QueryLimits& limits = {});

// Answer, one page further on: near and box return the matches ranked offset + 1 ..
// offset + request.limit in Answer's order (Answer is offset 0), and *matched (if given) receives
// how many tags matched in all (where: 0 or 1). Past the last match the page is empty.
transport::InventoryReplyMsg AnswerPage(const TagStore& store,
                                        const transport::InventoryRequestMsg& request,
                                        const QueryLimits& limits, size_t offset, size_t* matched);

// Where a result's distance_m is measured from: the centre (near) or the box centre (box);
// false for where.
bool DistanceOrigin(const transport::InventoryRequestMsg& request, double* x_m, double* y_m);

// "where", "near", "box".
const char* QueryKindName(transport::QueryKind kind);
// "ok", "not_found", "invalid_argument", "unavailable", "internal".
const char* ReplyStatusName(transport::ReplyStatus status);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_QUERY_ENGINE_H_
