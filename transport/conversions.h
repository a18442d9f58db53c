#ifndef TAGFLEET_TRANSPORT_CONVERSIONS_H_
#define TAGFLEET_TRANSPORT_CONVERSIONS_H_

#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/tag_dictionary.h"
#include "tagfleet.h"
#include "transport/messages.h"

// Conversions between the messages of messages.h and the generated wire types. ToWire fails
// with kInvalidArgument when a message does not fit the wire bounds (an id longer than 64
// characters, more reads than a sequence holds, ...). FromWire expects a sample that passed
// validation.h and still fails cleanly, never crashes, on one that did not.
namespace tagfleet::transport {

// A wire sample with the buffers its sequences point into. It points into itself, so it is
// neither copyable nor movable; it stays valid until destroyed or filled again.
template <typename Wire>
struct WireHolder {
  WireHolder() = default;
  WireHolder(const WireHolder&) = delete;
  WireHolder& operator=(const WireHolder&) = delete;
  Wire sample{};
};

struct InquiryWire : WireHolder<tagfleet_wire_Inquiry> {
  std::vector<tagfleet_wire_AntennaReads> antennas;
  std::vector<std::vector<tagfleet_wire_TagRead>> reads;
};
struct TrajectoryWire : WireHolder<tagfleet_wire_Trajectory> {
  std::vector<tagfleet_wire_StampedPose2> nodes;
};
struct InventoryReplyWire : WireHolder<tagfleet_wire_InventoryReply> {
  std::vector<tagfleet_wire_TagMapEntry> results;
  std::vector<tagfleet_wire_TagChange> changes;
};
struct NodeStatusWire : WireHolder<tagfleet_wire_NodeStatus> {
  std::vector<tagfleet_wire_Counter> counters;
};
using OdometryWire = WireHolder<tagfleet_wire_Odometry>;
using AckWire = WireHolder<tagfleet_wire_Ack>;
using TagMapEntryWire = WireHolder<tagfleet_wire_TagMapEntry>;
using InventoryRequestWire = WireHolder<tagfleet_wire_InventoryRequest>;

// Tag indices of msg.inquiry are looked up in `dictionary`; antennas keep msg's order.
[[nodiscard]] Status ToWire(const InquiryMsg& msg, const slam::TagDictionary& dictionary,
                            InquiryWire* out);
[[nodiscard]] Status ToWire(const OdometryMsg& msg, OdometryWire* out);
[[nodiscard]] Status ToWire(const AckMsg& msg, AckWire* out);
[[nodiscard]] Status ToWire(const TrajectoryMsg& msg, TrajectoryWire* out);
[[nodiscard]] Status ToWire(const TagMapEntryMsg& msg, TagMapEntryWire* out);
[[nodiscard]] Status ToWire(const InventoryRequestMsg& msg, InventoryRequestWire* out);
[[nodiscard]] Status ToWire(const InventoryReplyMsg& msg, InventoryReplyWire* out);
[[nodiscard]] Status ToWire(const StatusMsg& msg, NodeStatusWire* out);

// The fingerprint gets one count list per entry of `known_antennas`, in that order; EPCs are
// interned into `dictionary`. The counts come out canonical (sorted by tag index).
[[nodiscard]] StatusOr<InquiryMsg> FromWire(const tagfleet_wire_Inquiry& s,
                                            const std::vector<std::string>& known_antennas,
                                            slam::TagDictionary& dictionary);
// The EPCs of a valid inquiry (validation.h) that `dictionary` does not hold, each counted once.
size_t CountNewTags(const tagfleet_wire_Inquiry& s, const slam::TagDictionary& dictionary);
[[nodiscard]] StatusOr<OdometryMsg> FromWire(const tagfleet_wire_Odometry& s);
[[nodiscard]] StatusOr<AckMsg> FromWire(const tagfleet_wire_Ack& s);
[[nodiscard]] StatusOr<TrajectoryMsg> FromWire(const tagfleet_wire_Trajectory& s);
[[nodiscard]] StatusOr<TagMapEntryMsg> FromWire(const tagfleet_wire_TagMapEntry& s);
[[nodiscard]] StatusOr<InventoryRequestMsg> FromWire(const tagfleet_wire_InventoryRequest& s);
[[nodiscard]] StatusOr<InventoryReplyMsg> FromWire(const tagfleet_wire_InventoryReply& s);
[[nodiscard]] StatusOr<StatusMsg> FromWire(const tagfleet_wire_NodeStatus& s);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_CONVERSIONS_H_
