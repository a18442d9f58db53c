#include "services/inventory/query_engine.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "services/inventory/change_query.h"

namespace tagfleet::inventory {
namespace {

using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagMapEntryMsg;

Status CheckPoint(const char* what, double x, double y, const QueryLimits& limits) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    return InvalidArgumentError(fmt::format("{} ({}, {}) is not a finite point", what, x, y));
  }
  if (std::abs(x) > limits.max_abs_coordinate_m || std::abs(y) > limits.max_abs_coordinate_m) {
    return InvalidArgumentError(fmt::format("{} ({}, {}) lies outside ±{} m of the map origin",
                                            what, x, y, limits.max_abs_coordinate_m));
  }
  return Status::Ok();
}

Status ValidateNear(const InventoryRequestMsg& r, const QueryLimits& limits) {
  TAGFLEET_RETURN_IF_ERROR(CheckPoint("near: centre", r.x_m, r.y_m, limits));
  if (!std::isfinite(r.radius_m)) {
    return InvalidArgumentError(fmt::format("near: radius {} is not a finite number", r.radius_m));
  }
  if (r.radius_m < 0.0) {
    return InvalidArgumentError(
        fmt::format("near: radius {} m is negative; give a radius of 0 m or more", r.radius_m));
  }
  if (r.radius_m > limits.max_radius_m) {
    return InvalidArgumentError(fmt::format(
        "near: radius {} m exceeds the limit of {} m; use box queries to cover large areas",
        r.radius_m, limits.max_radius_m));
  }
  return Status::Ok();
}

Status ValidateBox(const InventoryRequestMsg& r, const QueryLimits& limits) {
  TAGFLEET_RETURN_IF_ERROR(CheckPoint("box: corner (x0, y0)", r.x0_m, r.y0_m, limits));
  TAGFLEET_RETURN_IF_ERROR(CheckPoint("box: corner (x1, y1)", r.x1_m, r.y1_m, limits));
  if (r.x0_m > r.x1_m || r.y0_m > r.y1_m) {
    return InvalidArgumentError(fmt::format(
        "box: inverted box, {}; give the corner with the smaller x and y first (x0 y0 x1 y1)",
        r.x0_m > r.x1_m ? fmt::format("x0 {} > x1 {}", r.x0_m, r.x1_m)
                        : fmt::format("y0 {} > y1 {}", r.y0_m, r.y1_m)));
  }
  const double area_m2 = (r.x1_m - r.x0_m) * (r.y1_m - r.y0_m);
  if (area_m2 > limits.max_box_area_m2) {
    return InvalidArgumentError(
        fmt::format("box: area {:g} m² exceeds the limit of {:g} m²; split it into smaller boxes",
                    area_m2, limits.max_box_area_m2));
  }
  return Status::Ok();
}

// At most 40 characters of `text` for a message, control characters as '?'.
std::string Printable(std::string_view text) {
  std::string shown;
  for (char c : text.substr(0, 40)) shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (text.size() > 40) shown += "...";
  return shown;
}

// A match and the key it is ordered by.
struct Ranked {
  double distance_m;
  const TagMapEntryMsg* entry;
};

bool RankedBefore(const Ranked& a, const Ranked& b) {
  return std::tie(a.distance_m, a.entry->epc) < std::tie(b.distance_m, b.entry->epc);
}

void FillRanked(std::vector<Ranked>& matches, const InventoryRequestMsg& request,
                const char* nearest_what, size_t offset, InventoryReplyMsg& reply) {
  const size_t limit = request.limit;
  const size_t matched = matches.size();
  const size_t begin = std::min(offset, matched);
  const size_t end = std::min(matched, offset + limit);
  if (end == matched) {
    std::sort(matches.begin(), matches.end(), RankedBefore);
  } else {
    std::partial_sort(matches.begin(), matches.begin() + static_cast<std::ptrdiff_t>(end),
                      matches.end(), RankedBefore);
  }
  if (offset == 0 && matched > limit) {
    reply.message = fmt::format("{} tags matched; the {} nearest {} are returned (limit {})",
                                matched, limit, nearest_what, limit);
  } else if (offset > 0 && begin < end) {
    reply.message = fmt::format("{} tags matched; those ranked {} to {} nearest {} are returned",
                                matched, begin + 1, end, nearest_what);
  } else if (offset > 0) {
    reply.message = fmt::format("{} tags matched; none is ranked beyond {}", matched, matched);
  }
  reply.results.reserve(end - begin);
  for (size_t i = begin; i < end; ++i) reply.results.push_back(*matches[i].entry);
}

}  // namespace

double Radius95M(double cov_xx_m2, double cov_xy_m2, double cov_yy_m2) {
  // Largest eigenvalue of [[xx, xy], [xy, yy]]: mean + sqrt(half-difference² + xy²).
  const double mean = 0.5 * (cov_xx_m2 + cov_yy_m2);
  const double half_diff = 0.5 * (cov_xx_m2 - cov_yy_m2);
  const double lambda_max = mean + std::hypot(half_diff, cov_xy_m2);
  return std::sqrt(kChi2TwoDof95 * std::max(0.0, lambda_max));
}

StatusOr<slam::Epc> ParseEpcText(std::string_view text) {
  if (std::optional<slam::Epc> epc = slam::Epc::Parse(text)) return *epc;
  // Quote at most what fits a reply message, and only printable characters.
  std::string shown;
  for (char c : text.substr(0, 40)) {
    shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  if (text.size() > 40) shown += "...";
  if (text.size() != slam::Epc::kHexDigits) {
    return InvalidArgumentError(
        fmt::format("malformed EPC '{}': expected {} hexadecimal digits, got {} characters", shown,
                    slam::Epc::kHexDigits, text.size()));
  }
  for (size_t i = 0; i < text.size(); ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(text[i]))) {
      return InvalidArgumentError(
          fmt::format("malformed EPC '{}': character {} ('{}') is not a hexadecimal digit", shown,
                      i + 1, shown[i]));
    }
  }
  return InvalidArgumentError(fmt::format("malformed EPC '{}'", shown));
}

StatusOr<uint32_t> ParseStateFilter(std::string_view text) {
  uint32_t mask = 0;
  std::string_view rest = text;
  while (true) {
    const size_t comma = rest.find(',');
    const std::string_view word = rest.substr(0, comma);
    const std::optional<slam::TagState> state = slam::ParseTagState(word);
    if (!state) {
      return InvalidArgumentError(fmt::format(
          "state filter '{}': {} is not a tag state; give one or more of {} separated by commas",
          Printable(text),
          word.empty() ? std::string("an empty name") : "'" + Printable(word) + "'",
          slam::TagStateNames()));
    }
    mask |= slam::TagStateBit(*state);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return mask;
}

std::string StateFilterText(uint32_t state_mask) {
  std::string out;
  for (slam::TagState s : slam::kTagStates) {
    if ((state_mask & slam::TagStateBit(s)) == 0) continue;
    if (!out.empty()) out += ',';
    out += slam::TagStateName(s);
  }
  return out;
}

Status ValidateRequest(const InventoryRequestMsg& request, const QueryLimits& limits) {
  if (request.limit == 0 || request.limit > limits.max_limit) {
    return InvalidArgumentError(fmt::format("{}: result limit {} is not in 1..{}",
                                            QueryKindName(request.kind), request.limit,
                                            limits.max_limit));
  }
  if ((request.state_mask & ~slam::kAllTagStatesMask) != 0) {
    return InvalidArgumentError(fmt::format("{}: state filter {:#x} names an unknown tag state",
                                            QueryKindName(request.kind), request.state_mask));
  }
  if (request.kind == QueryKind::kWhere && request.state_mask != 0) {
    return InvalidArgumentError(
        "where: a state filter applies to near and box queries; where returns the tag's state");
  }
  switch (request.kind) {
    case QueryKind::kWhere:
      return Status::Ok();  // A parsed Epc is always well formed.
    case QueryKind::kNear:
      return ValidateNear(request, limits);
    case QueryKind::kBox:
      return ValidateBox(request, limits);
    case QueryKind::kChanges:
      return ValidateChangesRequest(request);
  }
  return InvalidArgumentError("unknown query kind");
}

bool DistanceOrigin(const InventoryRequestMsg& r, double* x_m, double* y_m) {
  if (r.kind == QueryKind::kNear) {
    *x_m = r.x_m;
    *y_m = r.y_m;
    return true;
  }
  if (r.kind == QueryKind::kBox) {
    *x_m = 0.5 * (r.x0_m + r.x1_m);
    *y_m = 0.5 * (r.y0_m + r.y1_m);
    return true;
  }
  return false;
}

InventoryReplyMsg Answer(const TagStore& store, const InventoryRequestMsg& request,
                         const QueryLimits& limits) {
  return AnswerPage(store, request, limits, 0, nullptr);
}

InventoryReplyMsg AnswerPage(const TagStore& store, const InventoryRequestMsg& request,
                             const QueryLimits& limits, size_t offset, size_t* matched) {
  if (matched != nullptr) *matched = 0;
  InventoryReplyMsg reply;
  reply.client_id = request.client_id;
  reply.request_id = request.request_id;
  reply.map_version = store.map_version();
  if (const Status valid = ValidateRequest(request, limits); !valid.ok()) {
    reply.status = ReplyStatus::kInvalidArgument;
    reply.message = valid.message();
    return reply;
  }
  if (store.empty()) {
    reply.status = ReplyStatus::kUnavailable;
    reply.message = "no tag map received yet; retry later";
    return reply;
  }
  reply.status = ReplyStatus::kOk;
  std::vector<Ranked> matches;
  switch (request.kind) {
    case QueryKind::kWhere: {
      const TagMapEntryMsg* entry = store.Find(request.epc);
      if (entry == nullptr) {
        reply.status = ReplyStatus::kNotFound;
        reply.message = fmt::format("tag {} not seen", request.epc.ToString());
      } else {
        reply.results.push_back(*entry);
        if (matched != nullptr) *matched = 1;
      }
      return reply;
    }
    case QueryKind::kNear:
      store.ForEachInDisc(request.x_m, request.y_m, request.radius_m, [&](const TagMapEntryMsg& e) {
        if (!PassesStateFilter(request.state_mask, e.state)) return;
        matches.push_back({std::hypot(e.x_m - request.x_m, e.y_m - request.y_m), &e});
      });
      if (matched != nullptr) *matched = matches.size();
      FillRanked(matches, request, "to the centre", offset, reply);
      return reply;
    case QueryKind::kBox: {
      const double cx = 0.5 * (request.x0_m + request.x1_m);
      const double cy = 0.5 * (request.y0_m + request.y1_m);
      store.ForEachInBox(request.x0_m, request.y0_m, request.x1_m, request.y1_m,
                         [&](const TagMapEntryMsg& e) {
                           if (!PassesStateFilter(request.state_mask, e.state)) return;
                           matches.push_back({std::hypot(e.x_m - cx, e.y_m - cy), &e});
                         });
      if (matched != nullptr) *matched = matches.size();
      FillRanked(matches, request, "to the box centre", offset, reply);
      return reply;
    }
    case QueryKind::kChanges:
      break;  // Answered from the change log: AnswerChanges.
  }
  reply.status = ReplyStatus::kInternal;
  reply.message =
      fmt::format("{} queries are not answered from the tag store", QueryKindName(request.kind));
  return reply;
}

const char* QueryKindName(transport::QueryKind kind) {
  switch (kind) {
    case QueryKind::kWhere:
      return "where";
    case QueryKind::kNear:
      return "near";
    case QueryKind::kBox:
      return "box";
    case QueryKind::kChanges:
      return "changes";
  }
  return "unknown";
}

const char* ReplyStatusName(transport::ReplyStatus status) {
  switch (status) {
    case ReplyStatus::kOk:
      return "ok";
    case ReplyStatus::kNotFound:
      return "not_found";
    case ReplyStatus::kInvalidArgument:
      return "invalid_argument";
    case ReplyStatus::kUnavailable:
      return "unavailable";
    case ReplyStatus::kInternal:
      return "internal";
  }
  return "unknown";
}

}  // namespace tagfleet::inventory
