#ifndef TAGFLEET_TRANSPORT_CODECS_H_
#define TAGFLEET_TRANSPORT_CODECS_H_

#include <dds/dds.h>

#include <string_view>
#include <type_traits>
#include <vector>

#include "tagfleet.h"
#include "transport/conversions.h"
#include "transport/endpoint_options.h"
#include "transport/messages.h"
#include "transport/tag_change_conversions.h"
#include "transport/topics.h"
#include "transport/validation.h"

// Codec<Msg> ties a message of messages.h to its wire type, topic, QoS, conversions and
// checks; Publisher<Msg> and Subscriber<Msg> are written once against it.
//
//   Wire, Holder              generated type, and the holder ToWire fills
//   kTopic, Qos()             topic name and profile
//   Descriptor()              generated topic descriptor
//   kSequenced                seq/stamp order is checked per source
//   kRobotBound               one robot's data, written in its partition (robot_partition.h)
//   kNodeBound                heartbeats: an agent's in its robot's partition, others outside
//   kUnregisterAfterWrite     each sample is its own instance (request/reply)
//   Encode(msg, options, h)   ToWire
//   Check(wire, options, l)   stateless checks (validation.h)
//   Decode(wire, options)     FromWire
//   Source(wire)              robot / client / node / EPC, for order checks and logs
namespace tagfleet::transport {

template <typename Msg>
struct Codec;

template <>
struct Codec<InquiryMsg> {
  using Wire = tagfleet_wire_Inquiry;
  using Holder = InquiryWire;
  static constexpr std::string_view kTopic = kInquiryTopic;
  static constexpr QosProfile Qos() { return InquiryQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_Inquiry_desc; }
  static constexpr bool kSequenced = true;
  static constexpr bool kRobotBound = true;
  static constexpr bool kNodeBound = false;
  static constexpr bool kUnregisterAfterWrite = false;
  static Status Encode(const InquiryMsg& m, const PublisherOptions& o, Holder* h) {
    if (o.dictionary == nullptr) {
      return FailedPreconditionError("inquiry publisher without a tag dictionary");
    }
    return ToWire(m, *o.dictionary, h);
  }
  static CheckResult Check(const Wire& w, const std::vector<std::string>* antennas,
                           const ValidationLimits& l) {
    return CheckInquiry(w, antennas, l);
  }
  static StatusOr<InquiryMsg> Decode(const Wire& w, const SubscriberOptions& o) {
    return FromWire(w, o.known_antennas, *o.dictionary);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.robot); }
  static uint64_t Seq(const Wire& w) { return w.seq; }
  static double Stamp(const Wire& w) { return w.stamp_s; }
};

template <>
struct Codec<OdometryMsg> {
  using Wire = tagfleet_wire_Odometry;
  using Holder = OdometryWire;
  static constexpr std::string_view kTopic = kOdometryTopic;
  static constexpr QosProfile Qos() { return OdometryQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_Odometry_desc; }
  static constexpr bool kSequenced = true;
  static constexpr bool kRobotBound = true;
  static constexpr bool kNodeBound = false;
  static constexpr bool kUnregisterAfterWrite = false;
  static Status Encode(const OdometryMsg& m, const PublisherOptions&, Holder* h) {
    return ToWire(m, h);
  }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckOdometry(w, l);
  }
  static StatusOr<OdometryMsg> Decode(const Wire& w, const SubscriberOptions&) {
    return FromWire(w);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.robot); }
  static uint64_t Seq(const Wire& w) { return w.seq; }
  static double Stamp(const Wire& w) { return w.stamp_s; }
};

// Codecs of unsequenced topics without per-message options share this shape.
template <typename MsgT, typename WireT, typename HolderT>
struct SimpleCodec {
  using Wire = WireT;
  using Holder = HolderT;
  static constexpr bool kSequenced = false;
  static constexpr bool kRobotBound = false;
  static constexpr bool kNodeBound = false;
  static constexpr bool kUnregisterAfterWrite = false;
  static Status Encode(const MsgT& m, const PublisherOptions&, Holder* h) { return ToWire(m, h); }
  static StatusOr<MsgT> Decode(const Wire& w, const SubscriberOptions&) { return FromWire(w); }
  static uint64_t Seq(const Wire&) { return 0; }
  static double Stamp(const Wire&) { return 0.0; }
};

template <>
struct Codec<AckMsg> : SimpleCodec<AckMsg, tagfleet_wire_Ack, AckWire> {
  static constexpr std::string_view kTopic = kAckTopic;
  static constexpr QosProfile Qos() { return AckQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_Ack_desc; }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckAck(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.robot); }
};

template <>
struct Codec<TrajectoryMsg> : SimpleCodec<TrajectoryMsg, tagfleet_wire_Trajectory, TrajectoryWire> {
  static constexpr std::string_view kTopic = kTrajectoryTopic;
  static constexpr QosProfile Qos() { return TrajectoryQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_Trajectory_desc; }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckTrajectory(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.robot); }
};

template <>
struct Codec<TagMapEntryMsg>
    : SimpleCodec<TagMapEntryMsg, tagfleet_wire_TagMapEntry, TagMapEntryWire> {
  static constexpr std::string_view kTopic = kTagMapTopic;
  static constexpr QosProfile Qos() { return TagMapQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_TagMapEntry_desc; }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckTagMapEntry(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.epc); }
};

template <>
struct Codec<TagChangeMsg> : SimpleCodec<TagChangeMsg, tagfleet_wire_TagChange, TagChangeWire> {
  static constexpr std::string_view kTopic = kTagChangeTopic;
  static constexpr QosProfile Qos() { return TagChangeQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_TagChange_desc; }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckTagChange(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.epc); }
};

template <>
struct Codec<InventoryRequestMsg>
    : SimpleCodec<InventoryRequestMsg, tagfleet_wire_InventoryRequest, InventoryRequestWire> {
  static constexpr std::string_view kTopic = kInventoryRequestTopic;
  static constexpr QosProfile Qos() { return InventoryRequestQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_InventoryRequest_desc; }
  static constexpr bool kUnregisterAfterWrite = true;
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckInventoryRequest(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.client_id); }
};

template <>
struct Codec<InventoryReplyMsg>
    : SimpleCodec<InventoryReplyMsg, tagfleet_wire_InventoryReply, InventoryReplyWire> {
  static constexpr std::string_view kTopic = kInventoryReplyTopic;
  static constexpr QosProfile Qos() { return InventoryReplyQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_InventoryReply_desc; }
  static constexpr bool kUnregisterAfterWrite = true;
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckInventoryReply(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.client_id); }
};

template <>
struct Codec<StatusMsg> : SimpleCodec<StatusMsg, tagfleet_wire_NodeStatus, NodeStatusWire> {
  static constexpr std::string_view kTopic = kStatusTopic;
  static constexpr QosProfile Qos() { return StatusQos(); }
  static const dds_topic_descriptor_t& Descriptor() { return tagfleet_wire_NodeStatus_desc; }
  // An agent's heartbeats are written in its robot's partition, every other node's in the
  // plain one; readers take both and check each against its writer (robot_partition.h).
  static constexpr bool kNodeBound = true;
  static bool IsAgent(const Wire& w) { return w.kind == tagfleet_wire_NODE_AGENT; }
  static CheckResult Check(const Wire& w, const std::vector<std::string>*,
                           const ValidationLimits& l) {
    return CheckNodeStatus(w, l);
  }
  static std::string_view Source(const Wire& w) { return WireString(w.node); }
};

// Inventory topics filter by client; the rest have no client.
template <typename Msg>
constexpr bool kHasClientId =
    std::is_same_v<Msg, InventoryRequestMsg> || std::is_same_v<Msg, InventoryReplyMsg>;

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_CODECS_H_
