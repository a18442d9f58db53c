#include "services/inventory/change_query.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <optional>

#include "slam/core/tag_change.h"

namespace tagfleet::inventory {
namespace {

using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::ReplyStatus;

std::string Printable(std::string_view text) {
  std::string shown;
  for (char c : text.substr(0, 40)) shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (text.size() > 40) shown += "...";
  return shown;
}

}  // namespace

StatusOr<uint32_t> ParseChangeKindFilter(std::string_view text) {
  uint32_t mask = 0;
  std::string_view rest = text;
  while (true) {
    const size_t comma = rest.find(',');
    const std::string_view word = rest.substr(0, comma);
    const std::optional<slam::TagChangeKind> kind = slam::ParseTagChangeKind(word);
    if (!kind) {
      return InvalidArgumentError(fmt::format(
          "change kind filter '{}': {} is not a change kind; give one or more of {} separated by "
          "commas",
          Printable(text),
          word.empty() ? std::string("an empty name") : "'" + Printable(word) + "'",
          slam::TagChangeKindNames()));
    }
    mask |= transport::TagChangeKindBit(*kind);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return mask;
}

std::string ChangeKindFilterText(uint32_t mask) {
  std::string out;
  for (slam::TagChangeKind k : slam::kTagChangeKinds) {
    if ((mask & transport::TagChangeKindBit(k)) == 0) continue;
    if (!out.empty()) out += ',';
    out += slam::TagChangeKindName(k);
  }
  return out;
}

Status ValidateChangesRequest(const InventoryRequestMsg& r) {
  if (!std::isfinite(r.since_s)) {
    return InvalidArgumentError(
        fmt::format("changes: since {} s is not a finite number", r.since_s));
  }
  if (r.since_s < 0.0) {
    return InvalidArgumentError(fmt::format(
        "changes: since {} s is negative; give a fleet-clock time of 0 s or more", r.since_s));
  }
  if ((r.change_kind_mask & ~transport::AllTagChangeKindsMask()) != 0) {
    return InvalidArgumentError(
        fmt::format("changes: change kind filter {:#x} names an unknown "
                    "kind",
                    r.change_kind_mask));
  }
  if (r.state_mask != 0) {
    return InvalidArgumentError(
        "changes: a state filter applies to near and box queries; filter changes by kind");
  }
  return Status::Ok();
}

InventoryReplyMsg AnswerChanges(const ChangeLog& log, const InventoryRequestMsg& request,
                                const QueryLimits& limits, size_t* matched) {
  if (matched != nullptr) *matched = 0;
  InventoryReplyMsg reply;
  reply.client_id = request.client_id;
  reply.request_id = request.request_id;
  reply.map_version = log.map_version();
  if (const Status valid = ValidateRequest(request, limits); !valid.ok()) {
    reply.status = ReplyStatus::kInvalidArgument;
    reply.message = valid.message();
    return reply;
  }
  reply.status = ReplyStatus::kOk;
  size_t n = 0;
  reply.changes = log.Select({.since_s = request.since_s,
                              .kind_mask = request.change_kind_mask,
                              .after_seq = request.after_seq,
                              .limit = request.limit},
                             &n);
  if (matched != nullptr) *matched = n;
  if (n > reply.changes.size()) {
    reply.message = fmt::format(
        "{} changes matched; the {} earliest by seq are returned (limit {}); continue after seq "
        "{}",
        n, reply.changes.size(), request.limit, reply.changes.back().seq);
  }
  return reply;
}

}  // namespace tagfleet::inventory
