#include "transport/validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <type_traits>

#include "slam/core/epc.h"
#include "slam/core/tag_change.h"
#include "slam/core/tag_state.h"
#include "transport/messages.h"

namespace tagfleet::transport {
namespace {

static_assert(ValidationLimits{}.max_antennas == tagfleet_wire_MAX_ANTENNAS);
static_assert(ValidationLimits{}.max_reads_per_antenna == tagfleet_wire_MAX_READS_PER_ANTENNA);
static_assert(ValidationLimits{}.max_trajectory_nodes == tagfleet_wire_MAX_TRAJECTORY_NODES);
static_assert(ValidationLimits{}.max_query_results == tagfleet_wire_MAX_QUERY_RESULTS);
static_assert(ValidationLimits{}.max_counters == tagfleet_wire_MAX_COUNTERS);

Rejection Reject(RejectReason reason, std::string detail) { return {reason, std::move(detail)}; }

// The field's bound is that of its kind of identifier (wire_limits.cc checks every field).
template <IdKind kKind, size_t N>
CheckResult CheckId(const char (&field)[N], const char* what) {
  static_assert(N - 1 == MaxIdLength(kKind));
  bool terminated = false;
  std::string_view id = WireString(field, &terminated);
  if (!terminated) return Reject(RejectReason::kBadText, fmt::format("{} unterminated", what));
  if (!IsValidId(id, kKind)) return Reject(RejectReason::kBadId, fmt::format("{} syntax", what));
  return std::nullopt;
}

// Free text: any bytes but ASCII control characters (UTF-8 passes).
template <size_t N>
CheckResult CheckText(const char (&field)[N], const char* what) {
  bool terminated = false;
  std::string_view text = WireString(field, &terminated);
  if (!terminated) return Reject(RejectReason::kBadText, fmt::format("{} unterminated", what));
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      return Reject(RejectReason::kBadText, fmt::format("{} has control characters", what));
    }
  }
  return std::nullopt;
}

template <size_t N>
std::optional<slam::Epc> ParseEpc(const char (&field)[N]) {
  bool terminated = false;
  std::string_view text = WireString(field, &terminated);
  if (!terminated) return std::nullopt;
  return slam::Epc::Parse(text);
}

CheckResult CheckFinite(std::initializer_list<double> values, const char* what) {
  for (double v : values) {
    if (!std::isfinite(v)) return Reject(RejectReason::kNonFinite, what);
  }
  return std::nullopt;
}

CheckResult CheckStamp(double stamp_s, const char* what) {
  if (!std::isfinite(stamp_s)) return Reject(RejectReason::kNonFinite, what);
  if (stamp_s < 0.0) return Reject(RejectReason::kOutOfRange, fmt::format("{} < 0", what));
  return std::nullopt;
}

CheckResult CheckPoint(double x_m, double y_m, const ValidationLimits& limits, const char* what) {
  if (auto r = CheckFinite({x_m, y_m}, what)) return r;
  if (std::abs(x_m) > limits.max_abs_coordinate_m || std::abs(y_m) > limits.max_abs_coordinate_m) {
    return Reject(RejectReason::kOutOfRange,
                  fmt::format("{} beyond {} m", what, limits.max_abs_coordinate_m));
  }
  return std::nullopt;
}

CheckResult CheckPose(const tagfleet_wire_StampedPose2& p, const ValidationLimits& limits,
                      const char* what) {
  if (auto r = CheckStamp(p.stamp_s, what)) return r;
  if (auto r = CheckPoint(p.x_m, p.y_m, limits, what)) return r;
  return CheckFinite({p.theta_rad}, what);
}

// The integer in a wire enum field, read without an enum-typed load: a C enum has no fixed
// underlying type in C++, so loading a value outside its enumerators is undefined behaviour.
template <typename E>
int64_t RawEnum(const E& field) {
  std::underlying_type_t<E> value;
  static_assert(sizeof value == sizeof field);
  std::memcpy(&value, &field, sizeof value);
  return static_cast<int64_t>(value);
}

bool EnumInRange(int64_t value, int64_t first, int64_t last) {
  return value >= first && value <= last;
}

CheckResult CheckListSize(uint32_t length, uint32_t limit, const char* what) {
  if (length > limit) {
    return Reject(RejectReason::kOversizedList, fmt::format("{} {} > {}", what, length, limit));
  }
  return std::nullopt;
}

}  // namespace

CheckResult CheckInquiry(const tagfleet_wire_Inquiry& s,
                         const std::vector<std::string>* known_antennas,
                         const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kRobot>(s.robot, "robot")) return r;
  if (s.seq == 0) return Reject(RejectReason::kOutOfRange, "seq 0 (sequences start at 1)");
  if (auto r = CheckStamp(s.stamp_s, "stamp_s")) return r;
  if (auto r = CheckListSize(s.antennas._length, limits.max_antennas, "antennas")) return r;
  std::vector<std::string_view> names;
  std::vector<slam::Epc> epcs;
  for (uint32_t a = 0; a < s.antennas._length; ++a) {
    const tagfleet_wire_AntennaReads& antenna = s.antennas._buffer[a];
    if (auto r = CheckId<IdKind::kAntenna>(antenna.name, "antenna name")) return r;
    const std::string_view name = WireString(antenna.name);
    if (known_antennas != nullptr &&
        std::find(known_antennas->begin(), known_antennas->end(), name) == known_antennas->end()) {
      return Reject(RejectReason::kUnknownAntenna, fmt::format("antenna '{}'", name));
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      return Reject(RejectReason::kDuplicateEntry, fmt::format("antenna '{}' twice", name));
    }
    names.push_back(name);
    if (auto r = CheckListSize(antenna.reads._length, limits.max_reads_per_antenna, "reads")) {
      return r;
    }
    epcs.clear();
    for (uint32_t i = 0; i < antenna.reads._length; ++i) {
      const tagfleet_wire_TagRead& read = antenna.reads._buffer[i];
      std::optional<slam::Epc> epc = ParseEpc(read.epc);
      if (!epc) return Reject(RejectReason::kMalformedEpc, fmt::format("antenna '{}'", name));
      if (read.count == 0 || read.count > limits.max_count_per_read) {
        return Reject(RejectReason::kBadCount,
                      fmt::format("count {} not in 1..{}", read.count, limits.max_count_per_read));
      }
      epcs.push_back(*epc);
    }
    std::sort(epcs.begin(), epcs.end());
    auto dup = std::adjacent_find(epcs.begin(), epcs.end());
    if (dup != epcs.end()) {
      return Reject(RejectReason::kDuplicateEntry,
                    fmt::format("EPC {} twice on antenna '{}'", dup->ToString(), name));
    }
  }
  return std::nullopt;
}

CheckResult CheckOdometry(const tagfleet_wire_Odometry& s, const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kRobot>(s.robot, "robot")) return r;
  if (s.seq == 0) return Reject(RejectReason::kOutOfRange, "seq 0 (sequences start at 1)");
  if (auto r = CheckStamp(s.stamp_s, "stamp_s")) return r;
  if (auto r = CheckPoint(s.x_m, s.y_m, limits, "pose")) return r;
  return CheckFinite({s.theta_rad}, "theta_rad");
}

CheckResult CheckAck(const tagfleet_wire_Ack& s, const ValidationLimits& /*limits*/) {
  if (auto r = CheckId<IdKind::kRobot>(s.robot, "robot")) return r;
  if (s.mapper_incarnation == 0) return Reject(RejectReason::kOutOfRange, "incarnation 0");
  return std::nullopt;
}

CheckResult CheckTrajectory(const tagfleet_wire_Trajectory& s, const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kRobot>(s.robot, "robot")) return r;
  if (auto r = CheckPose(s.latest, limits, "latest pose")) return r;
  if (auto r = CheckListSize(s.nodes._length, limits.max_trajectory_nodes, "nodes")) return r;
  for (uint32_t i = 0; i < s.nodes._length; ++i) {
    if (auto r = CheckPose(s.nodes._buffer[i], limits, "node")) return r;
    // slam::Trajectory requires strictly increasing stamps.
    if (i > 0 && s.nodes._buffer[i].stamp_s <= s.nodes._buffer[i - 1].stamp_s) {
      return Reject(RejectReason::kStampBackwards,
                    fmt::format("node {} not after node {}", i, i - 1));
    }
  }
  if (s.nodes._length > 0 && s.latest.stamp_s < s.nodes._buffer[s.nodes._length - 1].stamp_s) {
    return Reject(RejectReason::kStampBackwards, "latest pose before the last node");
  }
  return std::nullopt;
}

CheckResult CheckTagMapEntry(const tagfleet_wire_TagMapEntry& s, const ValidationLimits& limits) {
  if (!ParseEpc(s.epc)) return Reject(RejectReason::kMalformedEpc, "epc");
  if (auto r = CheckPoint(s.x_m, s.y_m, limits, "position")) return r;
  if (auto r = CheckFinite({s.cov_xx_m2, s.cov_xy_m2, s.cov_yy_m2}, "covariance")) return r;
  // Positive semi-definite, with slack for rounding in the estimator.
  const double slack = 1e-9 * std::max(1.0, s.cov_xx_m2 * s.cov_yy_m2);
  if (s.cov_xx_m2 < 0.0 || s.cov_yy_m2 < 0.0 ||
      s.cov_xx_m2 * s.cov_yy_m2 - s.cov_xy_m2 * s.cov_xy_m2 < -slack) {
    return Reject(RejectReason::kOutOfRange, "covariance not positive semi-definite");
  }
  if (s.n_reads == 0) return Reject(RejectReason::kBadCount, "n_reads 0");
  if (auto r = CheckStamp(s.last_seen_s, "last_seen_s")) return r;
  if (!EnumInRange(RawEnum(s.state), tagfleet_wire_TAG_PRESENT, tagfleet_wire_TAG_UNPLACED)) {
    return Reject(RejectReason::kOutOfRange, "unknown tag state");
  }
  return CheckId<IdKind::kRobot>(s.last_robot, "last_robot");
}

CheckResult CheckTagChange(const tagfleet_wire_TagChange& s, const ValidationLimits& limits) {
  if (!ParseEpc(s.epc)) return Reject(RejectReason::kMalformedEpc, "epc");
  if (!EnumInRange(RawEnum(s.kind), tagfleet_wire_CHANGE_MOVED, tagfleet_wire_CHANGE_MISSING)) {
    return Reject(RejectReason::kOutOfRange, "unknown tag change kind");
  }
  if (s.seq == 0) return Reject(RejectReason::kOutOfRange, "seq 0 (changes count from 1)");
  if (auto r = CheckStamp(s.detected_s, "detected_s")) return r;
  if (auto r = CheckStamp(s.change_s, "change_s")) return r;
  // Both positions are checked, carried or not: an absent one is 0 from a well-behaved sender.
  if (auto r = CheckPoint(s.old_x_m, s.old_y_m, limits, "old position")) return r;
  return CheckPoint(s.new_x_m, s.new_y_m, limits, "new position");
}

CheckResult CheckInventoryRequest(const tagfleet_wire_InventoryRequest& s,
                                  const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kClient>(s.client_id, "client_id")) return r;
  if (auto r = CheckFinite({s.x_m, s.y_m, s.radius_m, s.x0_m, s.y0_m, s.x1_m, s.y1_m},
                           "query coordinates")) {
    return r;
  }
  if (s.limit == 0 || s.limit > limits.max_query_results) {
    return Reject(RejectReason::kOutOfRange,
                  fmt::format("limit {} not in 1..{}", s.limit, limits.max_query_results));
  }
  if (!EnumInRange(RawEnum(s.kind), tagfleet_wire_QUERY_WHERE, tagfleet_wire_QUERY_CHANGES)) {
    return Reject(RejectReason::kOutOfRange, "unknown query kind");
  }
  if ((s.state_mask & ~slam::kAllTagStatesMask) != 0) {
    return Reject(RejectReason::kOutOfRange,
                  fmt::format("state_mask {:#x} names an unknown tag state", s.state_mask));
  }
  if ((s.change_kind_mask & ~AllTagChangeKindsMask()) != 0) {
    return Reject(
        RejectReason::kOutOfRange,
        fmt::format("change_kind_mask {:#x} names an unknown change kind", s.change_kind_mask));
  }
  if (auto r = CheckFinite({s.since_s}, "since_s")) return r;
  switch (s.kind) {
    case tagfleet_wire_QUERY_WHERE:
      if (!ParseEpc(s.epc)) return Reject(RejectReason::kMalformedEpc, "epc");
      return std::nullopt;
    case tagfleet_wire_QUERY_NEAR:
      if (auto r = CheckPoint(s.x_m, s.y_m, limits, "centre")) return r;
      if (s.radius_m < 0.0 || s.radius_m > 2.0 * limits.max_abs_coordinate_m) {
        return Reject(RejectReason::kOutOfRange, "radius_m");
      }
      return std::nullopt;
    case tagfleet_wire_QUERY_BOX:
      if (auto r = CheckPoint(s.x0_m, s.y0_m, limits, "box corner")) return r;
      if (auto r = CheckPoint(s.x1_m, s.y1_m, limits, "box corner")) return r;
      if (s.x0_m > s.x1_m || s.y0_m > s.y1_m) {
        return Reject(RejectReason::kOutOfRange, "box with x0 > x1 or y0 > y1");
      }
      return std::nullopt;
    case tagfleet_wire_QUERY_CHANGES:
      return CheckStamp(s.since_s, "since_s");
  }
  return Reject(RejectReason::kOutOfRange, "unknown query kind");
}

CheckResult CheckInventoryReply(const tagfleet_wire_InventoryReply& s,
                                const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kClient>(s.client_id, "client_id")) return r;
  if (!EnumInRange(RawEnum(s.status), tagfleet_wire_REPLY_OK, tagfleet_wire_REPLY_INTERNAL)) {
    return Reject(RejectReason::kOutOfRange, "unknown reply status");
  }
  if (auto r = CheckText(s.message, "message")) return r;
  if (auto r = CheckListSize(s.results._length, limits.max_query_results, "results")) return r;
  for (uint32_t i = 0; i < s.results._length; ++i) {
    if (auto r = CheckTagMapEntry(s.results._buffer[i], limits)) {
      r->detail = fmt::format("result {}: {}", i, r->detail);
      return r;
    }
  }
  if (auto r = CheckListSize(s.changes._length, limits.max_query_results, "changes")) return r;
  for (uint32_t i = 0; i < s.changes._length; ++i) {
    if (auto r = CheckTagChange(s.changes._buffer[i], limits)) {
      r->detail = fmt::format("change {}: {}", i, r->detail);
      return r;
    }
  }
  return std::nullopt;
}

CheckResult CheckNodeStatus(const tagfleet_wire_NodeStatus& s, const ValidationLimits& limits) {
  if (auto r = CheckId<IdKind::kNode>(s.node, "node")) return r;
  if (!EnumInRange(RawEnum(s.kind), tagfleet_wire_NODE_AGENT, tagfleet_wire_NODE_TOOL)) {
    return Reject(RejectReason::kOutOfRange, "unknown node kind");
  }
  if (!EnumInRange(RawEnum(s.state), tagfleet_wire_STATE_STARTING, tagfleet_wire_STATE_STOPPING)) {
    return Reject(RejectReason::kOutOfRange, "unknown node state");
  }
  if (auto r = CheckStamp(s.stamp_s, "stamp_s")) return r;
  if (auto r = CheckText(s.detail, "detail")) return r;
  if (auto r = CheckListSize(s.counters._length, limits.max_counters, "counters")) return r;
  std::vector<std::string_view> names;
  for (uint32_t i = 0; i < s.counters._length; ++i) {
    if (auto r = CheckId<IdKind::kCounter>(s.counters._buffer[i].name, "counter name")) return r;
    const std::string_view name = WireString(s.counters._buffer[i].name);
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      return Reject(RejectReason::kDuplicateEntry, fmt::format("counter '{}' twice", name));
    }
    names.push_back(name);
  }
  return std::nullopt;
}

}  // namespace tagfleet::transport
