#ifndef TAGFLEET_TRANSPORT_REJECTION_H_
#define TAGFLEET_TRANSPORT_REJECTION_H_

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace tagfleet::transport {

// Why a received sample was dropped. docs/wire-protocol.md lists the rule behind each reason.
enum class RejectReason : uint8_t {
  kBadId,           // robot, client, node, antenna or counter name breaks its syntax
  kBadText,         // free text with control characters, or a string without terminator
  kNonFinite,       // NaN or infinity in a number
  kOutOfRange,      // a finite number outside its range (coordinates, covariance, limit, ...)
  kBadCount,        // a detection count of 0 or above the limit
  kOversizedList,   // a list longer than the receiver's limit
  kMalformedEpc,    // not 24 hex digits
  kUnknownAntenna,  // antenna name not in the receiver's antenna list
  kDuplicateEntry,  // the same antenna, EPC or counter twice in one list
  kStaleSeq,        // seq not above the last accepted one of that robot: a resend, not an error
  kStampBackwards,  // stamp before the last accepted one of that robot, or unordered nodes
  kRobotMismatch,   // a robot's sample from a writer outside that robot's partition
  kOverLimit,       // a valid sample beyond one of the receiver's per-robot budgets
};
inline constexpr size_t kNumRejectReasons = 13;

// Short snake_case name, stable for logs and status counters ("stale_seq").
const char* RejectReasonName(RejectReason reason);

struct Rejection {
  RejectReason reason;
  std::string detail;
};
// nullopt: the sample passes.
using CheckResult = std::optional<Rejection>;

// Receiver limits, tighter than or equal to the wire bounds of idl/tagfleet.idl.
struct ValidationLimits {
  uint32_t max_count_per_read = 1000;
  uint32_t max_antennas = 16;
  uint32_t max_reads_per_antenna = 4096;
  uint32_t max_trajectory_nodes = 100000;
  uint32_t max_query_results = 10000;
  uint32_t max_counters = 64;
  // Anything farther from the map origin is garbage, not a warehouse.
  double max_abs_coordinate_m = 1.0e6;
  // Robots (or clients) whose sequence state a subscriber keeps.
  uint32_t max_tracked_sources = 4096;
};

// Per-reason drop counters; safe to read from any thread while a subscriber updates them.
class RejectCounters {
 public:
  void Add(RejectReason reason) {
    counts_[static_cast<size_t>(reason)].fetch_add(1, std::memory_order_relaxed);
  }
  uint64_t count(RejectReason reason) const {
    return counts_[static_cast<size_t>(reason)].load(std::memory_order_relaxed);
  }
  uint64_t total() const {
    uint64_t sum = 0;
    for (const auto& c : counts_) sum += c.load(std::memory_order_relaxed);
    return sum;
  }

 private:
  std::array<std::atomic<uint64_t>, kNumRejectReasons> counts_{};
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_REJECTION_H_
