// Received wire samples (docs/wire-protocol.md): every topic type filled from the input as
// Cyclone's deserializer could deliver it (sequences within their IDL bounds, strings possibly
// without terminator, enums with any value their type can hold), then validated and converted.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "slam/core/tag_dictionary.h"
#include "transport/conversions.h"
#include "transport/tag_change_conversions.h"
#include "transport/validation.h"

namespace {

using namespace tagfleet;
using namespace tagfleet::transport;

// The most elements per sequence the fuzzer builds: far above every validation limit that
// matters for coverage, small enough to keep executions fast.
constexpr uint32_t kMaxElements = 64;

template <size_t N>
void FillText(FuzzedDataProvider& in, char (&field)[N]) {
  const std::string bytes = in.ConsumeBytesAsString(in.ConsumeIntegralInRange<size_t>(0, N));
  std::memset(field, 0, N);
  std::memcpy(field, bytes.data(), bytes.size());
}

// Any value an object of enum type E (enumerators 0..last) can hold: 0 to the smallest
// all-ones bit pattern >= last. Cyclone refuses larger values while deserializing, and loading
// one would be undefined behaviour, but the values between `last` and that bound are legal and
// reach the receivers' "unknown value" paths.
template <typename E>
E RawEnum(FuzzedDataProvider& in, uint32_t last) {
  uint32_t all_ones = 1;
  while (all_ones < last) all_ones = all_ones * 2 + 1;
  return static_cast<E>(in.ConsumeIntegralInRange<uint32_t>(0, all_ones));
}

double Number(FuzzedDataProvider& in) {
  // Mostly plausible values, sometimes any bit pattern (NaN, inf, huge, subnormal).
  if (in.ConsumeBool()) return in.ConsumeFloatingPointInRange<double>(-2e6, 2e6);
  const uint64_t bits = in.ConsumeIntegral<uint64_t>();
  double v;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

// A sequence buffer owned by the fuzzer (the wire structs hold plain pointers).
template <typename Seq, typename T>
void Attach(std::vector<T>& storage, Seq& seq) {
  seq._length = seq._maximum = static_cast<uint32_t>(storage.size());
  seq._buffer = storage.empty() ? nullptr : storage.data();
  seq._release = false;
}

void FuzzInquiry(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_Inquiry s{};
  FillText(in, s.robot);
  s.seq = in.ConsumeIntegral<uint64_t>();
  s.stamp_s = Number(in);
  std::vector<tagfleet_wire_AntennaReads> antennas(
      in.ConsumeIntegralInRange<uint32_t>(0, tagfleet_wire_MAX_ANTENNAS));
  std::vector<std::vector<tagfleet_wire_TagRead>> reads(antennas.size());
  for (size_t a = 0; a < antennas.size(); ++a) {
    if (in.ConsumeBool()) {
      std::strcpy(antennas[a].name, in.ConsumeBool() ? "left" : "right");
    } else {
      FillText(in, antennas[a].name);
    }
    reads[a].resize(in.ConsumeIntegralInRange<uint32_t>(0, kMaxElements));
    for (tagfleet_wire_TagRead& r : reads[a]) {
      FillText(in, r.epc);
      r.count = in.ConsumeIntegralInRange<uint32_t>(0, 1200);
    }
    Attach(reads[a], antennas[a].reads);
  }
  Attach(antennas, s.antennas);
  const std::vector<std::string> known = {"left", "right"};
  const CheckResult check = CheckInquiry(s, &known, limits);
  (void)CheckInquiry(s, nullptr, limits);
  slam::TagDictionary dictionary;
  const StatusOr<InquiryMsg> msg = FromWire(s, known, dictionary);
  // What the receiver accepts, it converts.
  if (!check && !msg.ok()) std::abort();
  if (msg.ok()) {
    InquiryWire wire;
    (void)ToWire(*msg, dictionary, &wire);
  }
}

void FuzzOdometry(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_Odometry s{};
  FillText(in, s.robot);
  s.seq = in.ConsumeIntegral<uint64_t>();
  s.stamp_s = Number(in);
  s.x_m = Number(in);
  s.y_m = Number(in);
  s.theta_rad = Number(in);
  const CheckResult check = CheckOdometry(s, limits);
  const StatusOr<OdometryMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FuzzAck(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_Ack s{};
  FillText(in, s.robot);
  s.mapper_incarnation = in.ConsumeIntegral<uint64_t>();
  s.inquiry_watermark = in.ConsumeIntegral<uint64_t>();
  s.odometry_watermark = in.ConsumeIntegral<uint64_t>();
  const CheckResult check = CheckAck(s, limits);
  const StatusOr<AckMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FillPose(FuzzedDataProvider& in, tagfleet_wire_StampedPose2& p) {
  p.stamp_s = Number(in);
  p.x_m = Number(in);
  p.y_m = Number(in);
  p.theta_rad = Number(in);
}

void FuzzTrajectory(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_Trajectory s{};
  FillText(in, s.robot);
  s.graph_version = in.ConsumeIntegral<uint64_t>();
  FillPose(in, s.latest);
  std::vector<tagfleet_wire_StampedPose2> nodes(
      in.ConsumeIntegralInRange<uint32_t>(0, kMaxElements));
  for (auto& n : nodes) FillPose(in, n);
  Attach(nodes, s.nodes);
  const CheckResult check = CheckTrajectory(s, limits);
  const StatusOr<TrajectoryMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FillEntry(FuzzedDataProvider& in, tagfleet_wire_TagMapEntry& e) {
  FillText(in, e.epc);
  e.x_m = Number(in);
  e.y_m = Number(in);
  e.cov_xx_m2 = Number(in);
  e.cov_xy_m2 = Number(in);
  e.cov_yy_m2 = Number(in);
  e.n_reads = in.ConsumeIntegral<uint32_t>();
  e.last_seen_s = Number(in);
  FillText(in, e.last_robot);
  e.map_version = in.ConsumeIntegral<uint64_t>();
  e.state = RawEnum<tagfleet_wire_TagState>(in, tagfleet_wire_TAG_UNPLACED);
}

void FuzzTagMapEntry(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_TagMapEntry s{};
  FillEntry(in, s);
  const CheckResult check = CheckTagMapEntry(s, limits);
  const StatusOr<TagMapEntryMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FuzzInventoryRequest(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_InventoryRequest s{};
  FillText(in, s.client_id);
  s.request_id = in.ConsumeIntegral<uint64_t>();
  s.kind = RawEnum<tagfleet_wire_QueryKind>(in, tagfleet_wire_QUERY_CHANGES);
  FillText(in, s.epc);
  for (double* v : {&s.x_m, &s.y_m, &s.radius_m, &s.x0_m, &s.y0_m, &s.x1_m, &s.y1_m}) {
    *v = Number(in);
  }
  s.limit = in.ConsumeIntegral<uint32_t>();
  s.state_mask = in.ConsumeIntegral<uint32_t>();
  s.since_s = Number(in);
  s.change_kind_mask = in.ConsumeIntegral<uint32_t>();
  s.after_seq = in.ConsumeIntegral<uint64_t>();
  const CheckResult check = CheckInventoryRequest(s, limits);
  const StatusOr<InventoryRequestMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FuzzInventoryReply(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_InventoryReply s{};
  FillText(in, s.client_id);
  s.request_id = in.ConsumeIntegral<uint64_t>();
  s.status = RawEnum<tagfleet_wire_ReplyStatus>(in, tagfleet_wire_REPLY_INTERNAL);
  FillText(in, s.message);
  s.map_version = in.ConsumeIntegral<uint64_t>();
  std::vector<tagfleet_wire_TagMapEntry> results(
      in.ConsumeIntegralInRange<uint32_t>(0, kMaxElements));
  for (auto& e : results) FillEntry(in, e);
  Attach(results, s.results);
  // The changes of a changes reply: the same checks and conversion as tagfleet/tag_change's.
  std::vector<tagfleet_wire_TagChange> changes(
      in.ConsumeIntegralInRange<uint32_t>(0, kMaxElements));
  for (auto& c : changes) {
    FillText(in, c.epc);
    c.kind = RawEnum<tagfleet_wire_TagChangeKind>(in, tagfleet_wire_CHANGE_MISSING);
    c.seq = in.ConsumeIntegral<uint64_t>();
    for (double* v : {&c.detected_s, &c.change_s, &c.old_x_m, &c.old_y_m, &c.new_x_m, &c.new_y_m})
      *v = Number(in);
    c.map_version = in.ConsumeIntegral<uint64_t>();
    if (!CheckTagChange(c, limits) && !TagChangeFromWire(c).ok()) std::abort();
  }
  Attach(changes, s.changes);
  const CheckResult check = CheckInventoryReply(s, limits);
  const StatusOr<InventoryReplyMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

void FuzzNodeStatus(FuzzedDataProvider& in, const ValidationLimits& limits) {
  tagfleet_wire_NodeStatus s{};
  FillText(in, s.node);
  s.kind = RawEnum<tagfleet_wire_NodeKind>(in, tagfleet_wire_NODE_TOOL);
  s.state = RawEnum<tagfleet_wire_NodeState>(in, tagfleet_wire_STATE_STOPPING);
  s.stamp_s = Number(in);
  FillText(in, s.detail);
  std::vector<tagfleet_wire_Counter> counters(in.ConsumeIntegralInRange<uint32_t>(0, kMaxElements));
  for (auto& c : counters) {
    FillText(in, c.name);
    c.value = in.ConsumeIntegral<uint64_t>();
  }
  Attach(counters, s.counters);
  const CheckResult check = CheckNodeStatus(s, limits);
  const StatusOr<StatusMsg> msg = FromWire(s);
  if (!check && !msg.ok()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  ValidationLimits limits;
  limits.max_reads_per_antenna = 32;  // Small limits, so that the fuzzer reaches them.
  limits.max_trajectory_nodes = 32;
  limits.max_query_results = 32;
  limits.max_counters = 32;
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      FuzzInquiry(in, limits);
      break;
    case 1:
      FuzzOdometry(in, limits);
      break;
    case 2:
      FuzzAck(in, limits);
      break;
    case 3:
      FuzzTrajectory(in, limits);
      break;
    case 4:
      FuzzTagMapEntry(in, limits);
      break;
    case 5:
      FuzzInventoryRequest(in, limits);
      break;
    case 6:
      FuzzInventoryReply(in, limits);
      break;
    default:
      FuzzNodeStatus(in, limits);
      break;
  }
  return 0;
}
