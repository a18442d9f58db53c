#include "transport/conversions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <string_view>
#include <utility>

#include "slam/core/fingerprint.h"
#include "transport/tag_change_conversions.h"
#include "transport/validation.h"

namespace tagfleet::transport {
namespace {

template <size_t N>
Status CopyString(std::string_view src, char (&dst)[N], const char* what) {
  if (src.size() > N - 1) {
    return InvalidArgumentError(
        fmt::format("{} is {} characters, the wire holds at most {}", what, src.size(), N - 1));
  }
  if (src.find('\0') != std::string_view::npos) {
    return InvalidArgumentError(fmt::format("{} contains a NUL character", what));
  }
  std::memcpy(dst, src.data(), src.size());
  dst[src.size()] = '\0';
  return Status::Ok();
}

template <size_t N>
std::string ToStdString(const char (&field)[N]) {
  return std::string(WireString(field));
}

template <size_t N>
StatusOr<slam::Epc> ParseWireEpc(const char (&field)[N]) {
  std::optional<slam::Epc> epc = slam::Epc::Parse(WireString(field));
  if (!epc) return InvalidArgumentError("malformed EPC");
  return *epc;
}

Status CheckLength(size_t length, size_t bound, const char* what) {
  if (length > bound) {
    return InvalidArgumentError(
        fmt::format("{} has {} entries, the wire holds at most {}", what, length, bound));
  }
  return Status::Ok();
}

template <typename Seq, typename T>
void PointSequence(std::vector<T>& storage, Seq* seq) {
  const auto n = static_cast<uint32_t>(storage.size());
  *seq = Seq{n, n, storage.empty() ? nullptr : storage.data(), false};
}

tagfleet_wire_StampedPose2 ToWirePose(double stamp_s, const slam::Pose2& p) {
  return tagfleet_wire_StampedPose2{stamp_s, p.x_m, p.y_m, p.theta_rad};
}

// A wire enum's bits as an integer: a sample that skipped deserialization (an in-process write of
// an unchecked struct) may hold a value outside the enumeration, and loading that as the enum
// type is undefined behaviour in C++.
template <typename E>
int32_t RawEnum(const E& e) {
  static_assert(sizeof(E) == sizeof(int32_t));
  int32_t v = 0;
  std::memcpy(&v, &e, sizeof(v));
  return v;
}

// The wire's enumerators are slam::TagState's numbers (slam/core/tag_state.h).
static_assert(tagfleet_wire_TAG_PRESENT == static_cast<int>(slam::TagState::kPresent));
static_assert(tagfleet_wire_TAG_MOVED == static_cast<int>(slam::TagState::kMoved));
static_assert(tagfleet_wire_TAG_MISSING == static_cast<int>(slam::TagState::kMissing));
static_assert(tagfleet_wire_TAG_UNPLACED == static_cast<int>(slam::TagState::kUnplaced));
static_assert(slam::kTagStates.size() == tagfleet_wire_TAG_UNPLACED + 1);

tagfleet_wire_TagState TagStateToWire(slam::TagState state) {
  return static_cast<tagfleet_wire_TagState>(static_cast<int>(state));
}

std::optional<slam::TagState> TagStateFromWire(int32_t state) {
  if (state < 0 || static_cast<size_t>(state) >= slam::kTagStates.size()) return std::nullopt;
  return static_cast<slam::TagState>(state);
}

Status TagMapEntryToWire(const TagMapEntryMsg& msg, tagfleet_wire_TagMapEntry* out) {
  *out = tagfleet_wire_TagMapEntry{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.epc.ToString(), out->epc, "epc"));
  out->x_m = msg.x_m;
  out->y_m = msg.y_m;
  out->cov_xx_m2 = msg.cov_xx_m2;
  out->cov_xy_m2 = msg.cov_xy_m2;
  out->cov_yy_m2 = msg.cov_yy_m2;
  out->n_reads = msg.n_reads;
  out->last_seen_s = msg.last_seen_s;
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.last_robot, out->last_robot, "last_robot"));
  out->map_version = msg.map_version;
  out->state = TagStateToWire(msg.state);
  return Status::Ok();
}

StatusOr<TagMapEntryMsg> TagMapEntryFromWire(const tagfleet_wire_TagMapEntry& s) {
  std::optional<slam::TagState> state = TagStateFromWire(RawEnum(s.state));
  if (!state) return InvalidArgumentError("unknown tag state");
  TAGFLEET_ASSIGN_OR_RETURN(slam::Epc epc, ParseWireEpc(s.epc));
  TagMapEntryMsg msg;
  msg.epc = epc;
  msg.x_m = s.x_m;
  msg.y_m = s.y_m;
  msg.cov_xx_m2 = s.cov_xx_m2;
  msg.cov_xy_m2 = s.cov_xy_m2;
  msg.cov_yy_m2 = s.cov_yy_m2;
  msg.n_reads = s.n_reads;
  msg.last_seen_s = s.last_seen_s;
  msg.last_robot = ToStdString(s.last_robot);
  msg.map_version = s.map_version;
  msg.state = *state;
  return msg;
}

tagfleet_wire_QueryKind KindToWire(QueryKind kind) {
  switch (kind) {
    case QueryKind::kWhere:
      return tagfleet_wire_QUERY_WHERE;
    case QueryKind::kNear:
      return tagfleet_wire_QUERY_NEAR;
    case QueryKind::kBox:
      return tagfleet_wire_QUERY_BOX;
    case QueryKind::kChanges:
      return tagfleet_wire_QUERY_CHANGES;
  }
  return tagfleet_wire_QUERY_WHERE;
}

std::optional<QueryKind> KindFromWire(int32_t kind) {
  switch (kind) {
    case tagfleet_wire_QUERY_WHERE:
      return QueryKind::kWhere;
    case tagfleet_wire_QUERY_NEAR:
      return QueryKind::kNear;
    case tagfleet_wire_QUERY_BOX:
      return QueryKind::kBox;
    case tagfleet_wire_QUERY_CHANGES:
      return QueryKind::kChanges;
  }
  return std::nullopt;
}

tagfleet_wire_ReplyStatus ReplyStatusToWire(ReplyStatus status) {
  switch (status) {
    case ReplyStatus::kOk:
      return tagfleet_wire_REPLY_OK;
    case ReplyStatus::kNotFound:
      return tagfleet_wire_REPLY_NOT_FOUND;
    case ReplyStatus::kInvalidArgument:
      return tagfleet_wire_REPLY_INVALID_ARGUMENT;
    case ReplyStatus::kUnavailable:
      return tagfleet_wire_REPLY_UNAVAILABLE;
    case ReplyStatus::kInternal:
      return tagfleet_wire_REPLY_INTERNAL;
  }
  return tagfleet_wire_REPLY_INTERNAL;
}

std::optional<ReplyStatus> ReplyStatusFromWire(int32_t status) {
  switch (status) {
    case tagfleet_wire_REPLY_OK:
      return ReplyStatus::kOk;
    case tagfleet_wire_REPLY_NOT_FOUND:
      return ReplyStatus::kNotFound;
    case tagfleet_wire_REPLY_INVALID_ARGUMENT:
      return ReplyStatus::kInvalidArgument;
    case tagfleet_wire_REPLY_UNAVAILABLE:
      return ReplyStatus::kUnavailable;
    case tagfleet_wire_REPLY_INTERNAL:
      return ReplyStatus::kInternal;
  }
  return std::nullopt;
}

tagfleet_wire_NodeKind NodeKindToWire(NodeKind kind) {
  switch (kind) {
    case NodeKind::kAgent:
      return tagfleet_wire_NODE_AGENT;
    case NodeKind::kMapper:
      return tagfleet_wire_NODE_MAPPER;
    case NodeKind::kInventory:
      return tagfleet_wire_NODE_INVENTORY;
    case NodeKind::kTool:
      return tagfleet_wire_NODE_TOOL;
  }
  return tagfleet_wire_NODE_TOOL;
}

std::optional<NodeKind> NodeKindFromWire(int32_t kind) {
  switch (kind) {
    case tagfleet_wire_NODE_AGENT:
      return NodeKind::kAgent;
    case tagfleet_wire_NODE_MAPPER:
      return NodeKind::kMapper;
    case tagfleet_wire_NODE_INVENTORY:
      return NodeKind::kInventory;
    case tagfleet_wire_NODE_TOOL:
      return NodeKind::kTool;
  }
  return std::nullopt;
}

tagfleet_wire_NodeState NodeStateToWire(NodeState state) {
  switch (state) {
    case NodeState::kStarting:
      return tagfleet_wire_STATE_STARTING;
    case NodeState::kRunning:
      return tagfleet_wire_STATE_RUNNING;
    case NodeState::kDegraded:
      return tagfleet_wire_STATE_DEGRADED;
    case NodeState::kStopping:
      return tagfleet_wire_STATE_STOPPING;
  }
  return tagfleet_wire_STATE_DEGRADED;
}

std::optional<NodeState> NodeStateFromWire(int32_t state) {
  switch (state) {
    case tagfleet_wire_STATE_STARTING:
      return NodeState::kStarting;
    case tagfleet_wire_STATE_RUNNING:
      return NodeState::kRunning;
    case tagfleet_wire_STATE_DEGRADED:
      return NodeState::kDegraded;
    case tagfleet_wire_STATE_STOPPING:
      return NodeState::kStopping;
  }
  return std::nullopt;
}

}  // namespace

Status ToWire(const InquiryMsg& msg, const slam::TagDictionary& dictionary, InquiryWire* out) {
  const slam::Fingerprint& fp = msg.inquiry.fingerprint;
  if (msg.antenna_names.size() != fp.antennas.size()) {
    return InvalidArgumentError(fmt::format("{} antenna names for {} count lists",
                                            msg.antenna_names.size(), fp.antennas.size()));
  }
  TAGFLEET_RETURN_IF_ERROR(CheckLength(fp.antennas.size(), tagfleet_wire_MAX_ANTENNAS, "antennas"));
  out->sample = tagfleet_wire_Inquiry{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.robot(), out->sample.robot, "robot"));
  out->sample.seq = msg.seq;
  out->sample.stamp_s = msg.inquiry.stamp_s;
  const size_t n = fp.antennas.size();
  out->antennas.assign(n, tagfleet_wire_AntennaReads{});
  out->reads.assign(n, {});
  for (size_t a = 0; a < n; ++a) {
    TAGFLEET_RETURN_IF_ERROR(CopyString(msg.antenna_names[a], out->antennas[a].name, "antenna"));
    const slam::SparseCounts& counts = fp.antennas[a];
    TAGFLEET_RETURN_IF_ERROR(
        CheckLength(counts.size(), tagfleet_wire_MAX_READS_PER_ANTENNA, "antenna reads"));
    std::vector<tagfleet_wire_TagRead>& reads = out->reads[a];
    reads.resize(counts.size());
    for (size_t i = 0; i < counts.size(); ++i) {
      if (counts[i].tag >= dictionary.size()) {
        return InvalidArgumentError(fmt::format("tag index {} not in the dictionary ({} tags)",
                                                counts[i].tag, dictionary.size()));
      }
      TAGFLEET_RETURN_IF_ERROR(
          CopyString(dictionary.epc(counts[i].tag).ToString(), reads[i].epc, "epc"));
      reads[i].count = counts[i].count;
    }
    PointSequence(reads, &out->antennas[a].reads);
  }
  PointSequence(out->antennas, &out->sample.antennas);
  return Status::Ok();
}

StatusOr<InquiryMsg> FromWire(const tagfleet_wire_Inquiry& s,
                              const std::vector<std::string>& known_antennas,
                              slam::TagDictionary& dictionary) {
  // Everything is parsed before anything is interned, so a bad sample leaves the dictionary
  // untouched.
  std::vector<std::vector<std::pair<slam::Epc, uint32_t>>> parsed(known_antennas.size());
  std::vector<bool> seen(known_antennas.size(), false);
  for (uint32_t a = 0; a < s.antennas._length; ++a) {
    const tagfleet_wire_AntennaReads& antenna = s.antennas._buffer[a];
    const std::string_view name = WireString(antenna.name);
    auto it = std::find(known_antennas.begin(), known_antennas.end(), name);
    if (it == known_antennas.end()) {
      return InvalidArgumentError(fmt::format("unknown antenna '{}'", name));
    }
    const auto index = static_cast<size_t>(it - known_antennas.begin());
    if (seen[index]) return InvalidArgumentError(fmt::format("antenna '{}' twice", name));
    seen[index] = true;
    parsed[index].reserve(antenna.reads._length);
    for (uint32_t i = 0; i < antenna.reads._length; ++i) {
      TAGFLEET_ASSIGN_OR_RETURN(slam::Epc epc, ParseWireEpc(antenna.reads._buffer[i].epc));
      parsed[index].emplace_back(epc, antenna.reads._buffer[i].count);
    }
  }
  InquiryMsg msg;
  msg.seq = s.seq;
  msg.antenna_names = known_antennas;
  msg.inquiry.robot = ToStdString(s.robot);
  msg.inquiry.stamp_s = s.stamp_s;
  msg.inquiry.fingerprint.antennas.resize(known_antennas.size());
  for (size_t a = 0; a < parsed.size(); ++a) {
    slam::SparseCounts& counts = msg.inquiry.fingerprint.antennas[a];
    counts.reserve(parsed[a].size());
    for (const auto& [epc, count] : parsed[a]) {
      counts.push_back(slam::TagCount{dictionary.Intern(epc), count});
    }
    slam::Canonicalize(counts);
  }
  return msg;
}

size_t CountNewTags(const tagfleet_wire_Inquiry& s, const slam::TagDictionary& dictionary) {
  // An EPC is once per antenna at most (validation), but may be on several antennas.
  std::vector<slam::Epc> fresh;
  for (uint32_t a = 0; a < s.antennas._length; ++a) {
    const tagfleet_wire_AntennaReads& antenna = s.antennas._buffer[a];
    for (uint32_t i = 0; i < antenna.reads._length; ++i) {
      StatusOr<slam::Epc> epc = ParseWireEpc(antenna.reads._buffer[i].epc);
      if (epc.ok() && !dictionary.Find(*epc)) fresh.push_back(*epc);
    }
  }
  std::sort(fresh.begin(), fresh.end());
  return static_cast<size_t>(std::unique(fresh.begin(), fresh.end()) - fresh.begin());
}

Status ToWire(const OdometryMsg& msg, OdometryWire* out) {
  out->sample = tagfleet_wire_Odometry{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.robot, out->sample.robot, "robot"));
  out->sample.seq = msg.seq;
  out->sample.stamp_s = msg.stamp_s;
  out->sample.x_m = msg.pose.x_m;
  out->sample.y_m = msg.pose.y_m;
  out->sample.theta_rad = msg.pose.theta_rad;
  return Status::Ok();
}

StatusOr<OdometryMsg> FromWire(const tagfleet_wire_Odometry& s) {
  OdometryMsg msg;
  msg.robot = ToStdString(s.robot);
  msg.seq = s.seq;
  msg.stamp_s = s.stamp_s;
  msg.pose = slam::Pose2(s.x_m, s.y_m, s.theta_rad);
  return msg;
}

Status ToWire(const AckMsg& msg, AckWire* out) {
  out->sample = tagfleet_wire_Ack{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.robot, out->sample.robot, "robot"));
  out->sample.mapper_incarnation = msg.incarnation;
  out->sample.inquiry_watermark = msg.inquiry_watermark;
  out->sample.odometry_watermark = msg.odometry_watermark;
  return Status::Ok();
}

StatusOr<AckMsg> FromWire(const tagfleet_wire_Ack& s) {
  return AckMsg{ToStdString(s.robot), s.mapper_incarnation, s.inquiry_watermark,
                s.odometry_watermark};
}

Status ToWire(const TrajectoryMsg& msg, TrajectoryWire* out) {
  const slam::Trajectory& nodes = msg.nodes;
  if (nodes.stamps_s.size() != nodes.poses.size()) {
    return InvalidArgumentError(fmt::format("trajectory with {} stamps for {} poses",
                                            nodes.stamps_s.size(), nodes.poses.size()));
  }
  TAGFLEET_RETURN_IF_ERROR(
      CheckLength(nodes.poses.size(), tagfleet_wire_MAX_TRAJECTORY_NODES, "trajectory"));
  out->sample = tagfleet_wire_Trajectory{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.robot, out->sample.robot, "robot"));
  out->sample.graph_version = msg.graph_version;
  out->sample.latest = ToWirePose(msg.latest_stamp_s, msg.latest_pose);
  out->sample.omitted_nodes = msg.omitted_nodes;
  out->nodes.resize(nodes.poses.size());
  for (size_t i = 0; i < nodes.poses.size(); ++i) {
    out->nodes[i] = ToWirePose(nodes.stamps_s[i], nodes.poses[i]);
  }
  PointSequence(out->nodes, &out->sample.nodes);
  return Status::Ok();
}

StatusOr<TrajectoryMsg> FromWire(const tagfleet_wire_Trajectory& s) {
  TrajectoryMsg msg;
  msg.robot = ToStdString(s.robot);
  msg.graph_version = s.graph_version;
  msg.latest_stamp_s = s.latest.stamp_s;
  msg.latest_pose = slam::Pose2(s.latest.x_m, s.latest.y_m, s.latest.theta_rad);
  msg.omitted_nodes = s.omitted_nodes;
  msg.nodes.stamps_s.reserve(s.nodes._length);
  msg.nodes.poses.reserve(s.nodes._length);
  for (uint32_t i = 0; i < s.nodes._length; ++i) {
    const tagfleet_wire_StampedPose2& p = s.nodes._buffer[i];
    msg.nodes.stamps_s.push_back(p.stamp_s);
    msg.nodes.poses.emplace_back(p.x_m, p.y_m, p.theta_rad);
  }
  return msg;
}

Status ToWire(const TagMapEntryMsg& msg, TagMapEntryWire* out) {
  return TagMapEntryToWire(msg, &out->sample);
}

StatusOr<TagMapEntryMsg> FromWire(const tagfleet_wire_TagMapEntry& s) {
  return TagMapEntryFromWire(s);
}

Status ToWire(const InventoryRequestMsg& msg, InventoryRequestWire* out) {
  tagfleet_wire_InventoryRequest& s = out->sample;
  s = tagfleet_wire_InventoryRequest{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.client_id, s.client_id, "client_id"));
  s.request_id = msg.request_id;
  s.kind = KindToWire(msg.kind);
  // The EPC travels only with the query that uses it.
  if (msg.kind == QueryKind::kWhere) {
    TAGFLEET_RETURN_IF_ERROR(CopyString(msg.epc.ToString(), s.epc, "epc"));
  }
  s.x_m = msg.x_m;
  s.y_m = msg.y_m;
  s.radius_m = msg.radius_m;
  s.x0_m = msg.x0_m;
  s.y0_m = msg.y0_m;
  s.x1_m = msg.x1_m;
  s.y1_m = msg.y1_m;
  s.limit = msg.limit;
  s.state_mask = msg.state_mask;
  s.since_s = msg.since_s;
  s.change_kind_mask = msg.change_kind_mask;
  s.after_seq = msg.after_seq;
  return Status::Ok();
}

StatusOr<InventoryRequestMsg> FromWire(const tagfleet_wire_InventoryRequest& s) {
  std::optional<QueryKind> kind = KindFromWire(RawEnum(s.kind));
  if (!kind) return InvalidArgumentError("unknown query kind");
  InventoryRequestMsg msg;
  msg.client_id = ToStdString(s.client_id);
  msg.request_id = s.request_id;
  msg.kind = *kind;
  if (*kind == QueryKind::kWhere) {
    TAGFLEET_ASSIGN_OR_RETURN(slam::Epc epc, ParseWireEpc(s.epc));
    msg.epc = epc;
  }
  msg.x_m = s.x_m;
  msg.y_m = s.y_m;
  msg.radius_m = s.radius_m;
  msg.x0_m = s.x0_m;
  msg.y0_m = s.y0_m;
  msg.x1_m = s.x1_m;
  msg.y1_m = s.y1_m;
  msg.limit = s.limit;
  msg.state_mask = s.state_mask;
  msg.since_s = s.since_s;
  msg.change_kind_mask = s.change_kind_mask;
  msg.after_seq = s.after_seq;
  return msg;
}

Status ToWire(const InventoryReplyMsg& msg, InventoryReplyWire* out) {
  TAGFLEET_RETURN_IF_ERROR(
      CheckLength(msg.results.size(), tagfleet_wire_MAX_QUERY_RESULTS, "results"));
  TAGFLEET_RETURN_IF_ERROR(
      CheckLength(msg.changes.size(), tagfleet_wire_MAX_QUERY_RESULTS, "changes"));
  tagfleet_wire_InventoryReply& s = out->sample;
  s = tagfleet_wire_InventoryReply{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.client_id, s.client_id, "client_id"));
  s.request_id = msg.request_id;
  s.status = ReplyStatusToWire(msg.status);
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.message, s.message, "message"));
  s.map_version = msg.map_version;
  out->results.resize(msg.results.size());
  for (size_t i = 0; i < msg.results.size(); ++i) {
    TAGFLEET_RETURN_IF_ERROR(TagMapEntryToWire(msg.results[i], &out->results[i]));
  }
  PointSequence(out->results, &s.results);
  out->changes.resize(msg.changes.size());
  for (size_t i = 0; i < msg.changes.size(); ++i) {
    TAGFLEET_RETURN_IF_ERROR(TagChangeToWire(msg.changes[i], &out->changes[i]));
  }
  PointSequence(out->changes, &s.changes);
  return Status::Ok();
}

StatusOr<InventoryReplyMsg> FromWire(const tagfleet_wire_InventoryReply& s) {
  std::optional<ReplyStatus> status = ReplyStatusFromWire(RawEnum(s.status));
  if (!status) return InvalidArgumentError("unknown reply status");
  InventoryReplyMsg msg;
  msg.client_id = ToStdString(s.client_id);
  msg.request_id = s.request_id;
  msg.status = *status;
  msg.message = ToStdString(s.message);
  msg.map_version = s.map_version;
  msg.results.reserve(s.results._length);
  for (uint32_t i = 0; i < s.results._length; ++i) {
    TAGFLEET_ASSIGN_OR_RETURN(TagMapEntryMsg entry, TagMapEntryFromWire(s.results._buffer[i]));
    msg.results.push_back(std::move(entry));
  }
  msg.changes.reserve(s.changes._length);
  for (uint32_t i = 0; i < s.changes._length; ++i) {
    TAGFLEET_ASSIGN_OR_RETURN(TagChangeMsg change, TagChangeFromWire(s.changes._buffer[i]));
    msg.changes.push_back(std::move(change));
  }
  return msg;
}

Status ToWire(const StatusMsg& msg, NodeStatusWire* out) {
  TAGFLEET_RETURN_IF_ERROR(
      CheckLength(msg.counters.size(), tagfleet_wire_MAX_COUNTERS, "counters"));
  tagfleet_wire_NodeStatus& s = out->sample;
  s = tagfleet_wire_NodeStatus{};
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.node, s.node, "node"));
  s.kind = NodeKindToWire(msg.kind);
  s.state = NodeStateToWire(msg.state);
  s.stamp_s = msg.stamp_s;
  TAGFLEET_RETURN_IF_ERROR(CopyString(msg.detail, s.detail, "detail"));
  out->counters.resize(msg.counters.size());
  for (size_t i = 0; i < msg.counters.size(); ++i) {
    TAGFLEET_RETURN_IF_ERROR(
        CopyString(msg.counters[i].first, out->counters[i].name, "counter name"));
    out->counters[i].value = msg.counters[i].second;
  }
  PointSequence(out->counters, &s.counters);
  return Status::Ok();
}

StatusOr<StatusMsg> FromWire(const tagfleet_wire_NodeStatus& s) {
  std::optional<NodeKind> kind = NodeKindFromWire(RawEnum(s.kind));
  std::optional<NodeState> state = NodeStateFromWire(RawEnum(s.state));
  if (!kind || !state) return InvalidArgumentError("unknown node kind or state");
  StatusMsg msg;
  msg.node = ToStdString(s.node);
  msg.kind = *kind;
  msg.state = *state;
  msg.stamp_s = s.stamp_s;
  msg.detail = ToStdString(s.detail);
  msg.counters.reserve(s.counters._length);
  for (uint32_t i = 0; i < s.counters._length; ++i) {
    msg.counters.emplace_back(ToStdString(s.counters._buffer[i].name), s.counters._buffer[i].value);
  }
  return msg;
}

}  // namespace tagfleet::transport
