#ifndef TAGFLEET_TRANSPORT_VALIDATION_H_
#define TAGFLEET_TRANSPORT_VALIDATION_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/identifier.h"
#include "tagfleet.h"
#include "transport/rejection.h"

// Stateless checks of received wire samples; the per-robot order checks live in
// sequence_tracker.h. Publishers run the same checks before writing, so a well-behaved sender
// never emits what a receiver would drop. Rules and reasons: docs/wire-protocol.md.
namespace tagfleet::transport {

// The text of a bounded wire string up to its terminator. An array without one (Cyclone's
// deserializer guarantees one; this is defence) gives an empty view and *terminated = false.
template <size_t N>
std::string_view WireString(const char (&field)[N], bool* terminated = nullptr) {
  size_t length = 0;
  while (length < N && field[length] != '\0') ++length;
  if (terminated != nullptr) *terminated = length < N;
  return std::string_view(field, length < N ? length : 0);
}

// known_antennas == nullptr skips the antenna-list check (senders do not know the receiver's).
CheckResult CheckInquiry(const tagfleet_wire_Inquiry& s,
                         const std::vector<std::string>* known_antennas,
                         const ValidationLimits& limits);
CheckResult CheckOdometry(const tagfleet_wire_Odometry& s, const ValidationLimits& limits);
CheckResult CheckAck(const tagfleet_wire_Ack& s, const ValidationLimits& limits);
CheckResult CheckTrajectory(const tagfleet_wire_Trajectory& s, const ValidationLimits& limits);
CheckResult CheckTagMapEntry(const tagfleet_wire_TagMapEntry& s, const ValidationLimits& limits);
CheckResult CheckTagChange(const tagfleet_wire_TagChange& s, const ValidationLimits& limits);
CheckResult CheckInventoryRequest(const tagfleet_wire_InventoryRequest& s,
                                  const ValidationLimits& limits);
CheckResult CheckInventoryReply(const tagfleet_wire_InventoryReply& s,
                                const ValidationLimits& limits);
CheckResult CheckNodeStatus(const tagfleet_wire_NodeStatus& s, const ValidationLimits& limits);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_VALIDATION_H_
