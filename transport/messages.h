#ifndef TAGFLEET_TRANSPORT_MESSAGES_H_
#define TAGFLEET_TRANSPORT_MESSAGES_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "slam/core/epc.h"
#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_change.h"
#include "slam/core/tag_state.h"

// The messages services and agents exchange, as plain C++ values. transport/ converts them to
// and from the wire types; nothing outside transport/ sees a generated IDL type. Field meanings
// and units are those of docs/wire-protocol.md.
namespace tagfleet::transport {

// tagfleet/inquiry. inquiry.fingerprint.antennas[i] holds the reads of antenna_names[i]. On
// receipt antenna_names is the subscriber's known antenna list (antennas absent from the sample
// have empty counts) and tag indices are those of the subscriber's dictionary.
struct InquiryMsg {
  uint64_t seq = 0;
  std::vector<std::string> antenna_names;
  slam::Inquiry inquiry;  // robot, stamp_s, fingerprint

  const std::string& robot() const { return inquiry.robot; }
  bool operator==(const InquiryMsg&) const = default;
};

// tagfleet/odometry
struct OdometryMsg {
  std::string robot;
  uint64_t seq = 0;
  double stamp_s = 0.0;
  slam::Pose2 pose;  // odom frame
};

// tagfleet/ack
struct AckMsg {
  std::string robot;
  uint64_t incarnation = 0;  // mapper start; never 0 on the wire
  uint64_t inquiry_watermark = 0;
  uint64_t odometry_watermark = 0;
  bool operator==(const AckMsg&) const = default;
};

// tagfleet/trajectory: corrected poses in the map frame.
struct TrajectoryMsg {
  std::string robot;
  uint64_t graph_version = 0;
  double latest_stamp_s = 0.0;
  slam::Pose2 latest_pose;
  slam::Trajectory nodes;  // may be empty: latest pose only
  // How many of the robot's poses come before nodes[0] and were not sent (docs/wire-protocol.md,
  // "Trajectory"): the mapper sends a bounded window of the most recent ones.
  uint32_t omitted_nodes = 0;
};

// tagfleet/tag_map, and the results of an inventory reply.
struct TagMapEntryMsg {
  slam::Epc epc;
  double x_m = 0.0;
  double y_m = 0.0;
  double cov_xx_m2 = 0.0;
  double cov_xy_m2 = 0.0;
  double cov_yy_m2 = 0.0;
  uint32_t n_reads = 0;
  double last_seen_s = 0.0;
  std::string last_robot;
  uint64_t map_version = 0;
  slam::TagState state = slam::TagState::kPresent;  // An older writer's entries arrive present.
  bool operator==(const TagMapEntryMsg&) const = default;
};

// tagfleet/tag_change, and the changes of an inventory reply. Positions the kind does not carry
// (slam::HasOldPosition, HasNewPosition) are 0.
struct TagChangeMsg {
  uint64_t seq = 0;  // From 1, in the mapper's detection order.
  slam::Epc epc;
  slam::TagChangeKind kind = slam::TagChangeKind::kMoved;
  double detected_s = 0.0;
  double change_s = 0.0;
  double old_x_m = 0.0, old_y_m = 0.0;
  double new_x_m = 0.0, new_y_m = 0.0;
  uint64_t map_version = 0;
  bool operator==(const TagChangeMsg&) const = default;
};

// The bit of a change kind in InventoryRequestMsg::change_kind_mask (the wire's, 1 << kind).
constexpr uint32_t TagChangeKindBit(slam::TagChangeKind kind) {
  return 1u << static_cast<uint32_t>(kind);
}
constexpr uint32_t AllTagChangeKindsMask() {
  uint32_t mask = 0;
  for (slam::TagChangeKind k : slam::kTagChangeKinds) mask |= TagChangeKindBit(k);
  return mask;
}

enum class QueryKind { kWhere, kNear, kBox, kChanges };

// tagfleet/inventory/request. Only the fields of `kind` are meaningful.
struct InventoryRequestMsg {
  std::string client_id;
  uint64_t request_id = 0;
  QueryKind kind = QueryKind::kWhere;
  slam::Epc epc;     // kWhere
  double x_m = 0.0;  // kNear
  double y_m = 0.0;
  double radius_m = 0.0;
  double x0_m = 0.0;  // kBox
  double y0_m = 0.0;
  double x1_m = 0.0;
  double y1_m = 0.0;
  uint32_t limit = 100;
  // kNear, kBox: only tags whose slam::TagStateBit is set; 0 = every state. A service older than
  // the field ignores it, so InventoryClient::Query also filters the results it receives.
  uint32_t state_mask = 0;
  // kChanges: changes detected at or after since_s, of the kinds in change_kind_mask
  // (TagChangeKindBit; 0 = every kind), with seq > after_seq, in seq order.
  double since_s = 0.0;
  uint32_t change_kind_mask = 0;
  uint64_t after_seq = 0;
  bool operator==(const InventoryRequestMsg&) const = default;
};

enum class ReplyStatus { kOk, kNotFound, kInvalidArgument, kUnavailable, kInternal };

// tagfleet/inventory/reply
struct InventoryReplyMsg {
  std::string client_id;
  uint64_t request_id = 0;
  ReplyStatus status = ReplyStatus::kOk;
  std::string message;
  uint64_t map_version = 0;
  std::vector<TagMapEntryMsg> results;
  std::vector<TagChangeMsg> changes;  // kChanges
  bool operator==(const InventoryReplyMsg&) const = default;
};

enum class NodeKind { kAgent, kMapper, kInventory, kTool };
enum class NodeState { kStarting, kRunning, kDegraded, kStopping };

// tagfleet/status: heartbeat of one agent or service.
struct StatusMsg {
  std::string node;
  NodeKind kind = NodeKind::kAgent;
  NodeState state = NodeState::kStarting;
  double stamp_s = 0.0;
  std::string detail;
  std::vector<std::pair<std::string, uint64_t>> counters;
  bool operator==(const StatusMsg&) const = default;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_MESSAGES_H_
