#include "transport/status_counters.h"

#include <array>
#include <string>

#include "common/identifier.h"
#include "transport/wire_limits.h"

namespace tagfleet::transport {
namespace {

using namespace counters;

constexpr std::array<CounterSpec, kNumRejectReasons> kRejected = {{
    {"rejected_bad_id", "samples refused: an id breaks its syntax", "samples"},
    {"rejected_bad_text", "samples refused: control characters or an unterminated string",
     "samples"},
    {"rejected_non_finite", "samples refused: NaN or infinity", "samples"},
    {"rejected_out_of_range", "samples refused: a number out of its range", "samples"},
    {"rejected_bad_count", "samples refused: a detection count of 0 or above the limit", "samples"},
    {"rejected_oversized_list", "samples refused: a list beyond the receiver's limit", "samples"},
    {"rejected_malformed_epc", "samples refused: an EPC that is not 24 hex digits", "samples"},
    {"rejected_unknown_antenna", "samples refused: an antenna the mapper was not given", "samples"},
    {"rejected_duplicate_entry", "samples refused: an antenna, EPC or counter twice", "samples"},
    {"rejected_stale_seq", "samples dropped: seq not above the last accepted (resends)", "samples"},
    {"rejected_stamp_backwards", "samples refused: a stamp before the last accepted", "samples"},
    {"rejected_robot_mismatch",
     "samples refused: a robot's data from a writer outside that robot's partition", "samples"},
    {"rejected_over_limit", "samples refused: the robot is over one of its budgets (--max-*)",
     "samples"},
}};

constexpr std::array kMapper = {
    kInquiriesReceived,
    kOdometryReceived,
    kInquiriesApplied,
    kOdometryApplied,
    kDuplicates,
    kHeld,
    kReordered,
    kHeldNow,
    kDroppedBufferFull,
    kDroppedRobotLimit,
    kDroppedHeldBytes,
    kLimitedNewTags,
    kLimitedInquiryRate,
    kPassedBackwards,
    kRejected[0],
    kRejected[1],
    kRejected[2],
    kRejected[3],
    kRejected[4],
    kRejected[5],
    kRejected[6],
    kRejected[7],
    kRejected[8],
    kRejected[9],
    kRejected[10],
    kRejected[11],
    kRejected[12],
    kRejectedTotal,
    kStoreErrors,
    kStoreDegraded,
    kStoreWriteFailures,
    kPipelineErrors,
    kRobots,
    kNodes,
    kLoopClosures,
    kClosuresInconsistent,
    kClosuresDropped,
    kFrames,
    kGraphVersion,
    kOptimizerRounds,
    kOptimizerDiscarded,
    kAcksPublished,
    kTrajectoriesPublished,
    kTagMapRounds,
    kTagsMapped,
    kTagEntriesPublished,
    kTagChangesPublished,
    kTagMapInquiries,
    kTagMapVersion,
    kPendingDetections,
    kIndexDocuments,
    kStoreTags,
    kStoreInquiries,
    kStoreOdometry,
    kStoreCombined,
    kStoreMemoryBytes,
    kWalBytesWritten,
    kStoreSyncs,
    kSnapshots,
    kSnapshotAgeS,
};
static_assert(kNumRejectReasons == 13, "one rejected_<reason> counter per RejectReason");

constexpr std::array kAgent = {
    kTotalMessages,      kTotalInquiries,   kGeneratedOdometry,
    kGeneratedInquiries, kLastSeq,          kSentSeq,
    kAckedSeq,           kOutbox,           kInFlight,
    kFirstSends,         kResends,          kRewindsReconnect,
    kRewindsIncarnation, kRewindsStall,     kAlreadyAcknowledged,
    kReconnects,         kWriteUnavailable, kTrajectories,
    kAgentGraphVersion,  kConnected,        kCorrectionMm,
    kSpoolRestored,      kSpoolDurableSeq,  kSpoolSyncs,
    kSpoolSegments,      kSpoolBytes,       kSpoolErrors,
    kLiveLines,          kLiveResent,       kLiveBadLines,
    kLiveSkewed,         kLiveUncovered,    kLiveConnections,
    kLiveDisconnects,    kLiveRefused,      kLiveBackpressurePauses,
};

constexpr std::array kInventory = {
    kTags,
    kTagUpdates,
    kTagMapRefused,
    kTagMapDropped,
    kRequests,
    kRequestsDropped,
    kQueriesWhere,
    kQueriesNear,
    kQueriesBox,
    kQueriesChanges,
    kTagChanges,
    kTagChangesReceived,
    kTagChangeDuplicates,
    kTagChangesDropped,
    kAnsweredOk,
    kNotFound,
    kInvalid,
    kUnavailable,
    kBusy,
    kShed,
    kUnclosed,
    kReplyFailures,
};

// Every name fits the wire and is unique within its node kind.
template <size_t N>
constexpr bool WellFormed(const std::array<CounterSpec, N>& specs) {
  for (size_t i = 0; i < N; ++i) {
    if (specs[i].name.empty() || specs[i].name.size() > kMaxCounterNameLength) return false;
    for (size_t j = 0; j < i; ++j)
      if (specs[i].name == specs[j].name) return false;
  }
  return true;
}
static_assert(WellFormed(kMapper) && WellFormed(kAgent) && WellFormed(kInventory));
static_assert(std::size(kMapper) <= kMaxCounters && std::size(kAgent) <= kMaxCounters &&
              std::size(kInventory) <= kMaxCounters);

constexpr std::array kCountingKinds = {NodeKind::kMapper, NodeKind::kAgent, NodeKind::kInventory};

}  // namespace

std::span<const CounterSpec> CountersOf(NodeKind kind) {
  switch (kind) {
    case NodeKind::kMapper:
      return kMapper;
    case NodeKind::kAgent:
      return kAgent;
    case NodeKind::kInventory:
      return kInventory;
    case NodeKind::kTool:
      return {};
  }
  return {};
}

std::span<const NodeKind> CountingNodeKinds() { return kCountingKinds; }

std::string_view NodeKindName(NodeKind kind) {
  switch (kind) {
    case NodeKind::kAgent:
      return "agent";
    case NodeKind::kMapper:
      return "mapper";
    case NodeKind::kInventory:
      return "inventory";
    case NodeKind::kTool:
      return "tool";
  }
  return "unknown";
}

std::string_view NodeStateName(NodeState state) {
  switch (state) {
    case NodeState::kStarting:
      return "STARTING";
    case NodeState::kRunning:
      return "RUNNING";
    case NodeState::kDegraded:
      return "DEGRADED";
    case NodeState::kStopping:
      return "STOPPING";
  }
  return "UNKNOWN";
}

std::string_view RejectedCounterName(RejectReason reason) {
  const size_t r = static_cast<size_t>(reason);
  return r < kRejected.size() ? kRejected[r].name : std::string_view("rejected_unknown");
}

const CounterSpec* FindCounter(NodeKind kind, std::string_view name) {
  for (const CounterSpec& spec : CountersOf(kind))
    if (spec.name == name) return &spec;
  return nullptr;
}

void AddCounter(StatusMsg& msg, const CounterSpec& spec, uint64_t value) {
  msg.counters.emplace_back(std::string(spec.name), value);
}

std::optional<uint64_t> CounterValue(const StatusMsg& msg, std::string_view name) {
  for (const auto& [n, v] : msg.counters)
    if (n == name) return v;
  return std::nullopt;
}

std::optional<uint64_t> CounterValue(const StatusMsg& msg, const CounterSpec& spec) {
  return CounterValue(msg, spec.name);
}

}  // namespace tagfleet::transport
