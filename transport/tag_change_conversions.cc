#include "transport/tag_change_conversions.h"

#include <cstring>
#include <optional>
#include <string>

#include "slam/core/tag_change.h"
#include "transport/validation.h"

namespace tagfleet::transport {
namespace {

// The wire's enumerators are slam::TagChangeKind's numbers (slam/core/tag_change.h).
static_assert(tagfleet_wire_CHANGE_MOVED == static_cast<int>(slam::TagChangeKind::kMoved));
static_assert(tagfleet_wire_CHANGE_APPEARED == static_cast<int>(slam::TagChangeKind::kAppeared));
static_assert(tagfleet_wire_CHANGE_MISSING == static_cast<int>(slam::TagChangeKind::kMissing));
static_assert(slam::kTagChangeKinds.size() == tagfleet_wire_CHANGE_MISSING + 1);

// The enum's bits as an integer: an unchecked in-process sample may hold any value, and loading
// that as the enum type is undefined behaviour.
int32_t RawKind(const tagfleet_wire_TagChangeKind& kind) {
  static_assert(sizeof(kind) == sizeof(int32_t));
  int32_t v = 0;
  std::memcpy(&v, &kind, sizeof(v));
  return v;
}

}  // namespace

Status TagChangeToWire(const TagChangeMsg& msg, tagfleet_wire_TagChange* out) {
  *out = tagfleet_wire_TagChange{};
  const std::string epc = msg.epc.ToString();
  static_assert(sizeof(out->epc) == static_cast<size_t>(slam::Epc::kHexDigits) + 1);
  std::memcpy(out->epc, epc.data(), epc.size());
  out->epc[epc.size()] = '\0';
  out->kind = static_cast<tagfleet_wire_TagChangeKind>(static_cast<int>(msg.kind));
  out->seq = msg.seq;
  out->detected_s = msg.detected_s;
  out->change_s = msg.change_s;
  if (slam::HasOldPosition(msg.kind)) {
    out->old_x_m = msg.old_x_m;
    out->old_y_m = msg.old_y_m;
  }
  if (slam::HasNewPosition(msg.kind)) {
    out->new_x_m = msg.new_x_m;
    out->new_y_m = msg.new_y_m;
  }
  out->map_version = msg.map_version;
  return Status::Ok();
}

StatusOr<TagChangeMsg> TagChangeFromWire(const tagfleet_wire_TagChange& s) {
  const int32_t kind = RawKind(s.kind);
  if (kind < 0 || static_cast<size_t>(kind) >= slam::kTagChangeKinds.size()) {
    return InvalidArgumentError("unknown tag change kind");
  }
  std::optional<slam::Epc> epc = slam::Epc::Parse(WireString(s.epc));
  if (!epc) return InvalidArgumentError("malformed EPC");
  TagChangeMsg msg;
  msg.seq = s.seq;
  msg.epc = *epc;
  msg.kind = static_cast<slam::TagChangeKind>(kind);
  msg.detected_s = s.detected_s;
  msg.change_s = s.change_s;
  if (slam::HasOldPosition(msg.kind)) {
    msg.old_x_m = s.old_x_m;
    msg.old_y_m = s.old_y_m;
  }
  if (slam::HasNewPosition(msg.kind)) {
    msg.new_x_m = s.new_x_m;
    msg.new_y_m = s.new_y_m;
  }
  msg.map_version = s.map_version;
  return msg;
}

Status ToWire(const TagChangeMsg& msg, TagChangeWire* out) {
  return TagChangeToWire(msg, &out->sample);
}

StatusOr<TagChangeMsg> FromWire(const tagfleet_wire_TagChange& s) { return TagChangeFromWire(s); }

}  // namespace tagfleet::transport
