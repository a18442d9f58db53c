#ifndef TAGFLEET_TRANSPORT_TOPICS_H_
#define TAGFLEET_TRANSPORT_TOPICS_H_

#include <string_view>

#include "transport/qos_profiles.h"

namespace tagfleet::transport {

// Topic names. Cyclone 0.10.2 accepts '/' in topic names (it was added for ROS 2), so the names
// are the ones of docs/wire-protocol.md unchanged; transport_test creates every one of them.
inline constexpr std::string_view kInquiryTopic = "tagfleet/inquiry";
inline constexpr std::string_view kOdometryTopic = "tagfleet/odometry";
inline constexpr std::string_view kAckTopic = "tagfleet/ack";
inline constexpr std::string_view kTrajectoryTopic = "tagfleet/trajectory";
inline constexpr std::string_view kTagMapTopic = "tagfleet/tag_map";
inline constexpr std::string_view kTagChangeTopic = "tagfleet/tag_change";
inline constexpr std::string_view kInventoryRequestTopic = "tagfleet/inventory/request";
inline constexpr std::string_view kInventoryReplyTopic = "tagfleet/inventory/reply";
inline constexpr std::string_view kStatusTopic = "tagfleet/status";

// A robot's inquiries and odometry travel in a partition of their own, named
// `<partition>/robot/<robot id>` (robot_partition.h): DDS Security grants a robot writers only
// in its own (deploy/security/make-credentials.sh reads this infix), and the mapper accepts a
// sample only from a writer in the partition of the robot it names. Robot ids cannot contain
// '/', so the part after the infix is exactly one robot's id.
inline constexpr std::string_view kRobotPartitionInfix = "/robot/";

// The QoS of each topic, used for its readers and its writers alike.

// Inquiries must not be lost (the mapper acks them), so keep-all; up to 1024 unread inquiries
// per robot (minutes of data at a few inquiries per second), 256 robots, 32768 in all.
constexpr QosProfile InquiryQos() { return LosslessStreamProfile(1024, 256, 32768); }
// Odometry arrives faster (tens of Hz); a lagging mapper may lose the oldest beyond 2000 per
// robot, and the agent resends from the ack watermark anyway.
constexpr QosProfile OdometryQos() { return DeepStreamProfile(2000); }
// Only the newest watermark matters; a restarting agent gets it from the writer's history.
constexpr QosProfile AckQos() { return LatestValueProfile(); }
constexpr QosProfile TrajectoryQos() { return LatestValueProfile(); }
// One instance per tag; a late-joining inventory replica gets the whole map.
constexpr QosProfile TagMapQos() { return LatestValueProfile(); }
// How many of the latest tag changes the mapper's writer keeps for a late reader (and a reader
// may fall behind by before the oldest are overwritten): samples of about 110 bytes in XCDR2,
// so about 450 KB in the writer and in each reader.
inline constexpr int32_t kTagChangeHistoryDepth = 4096;
// One keyless stream in detection order; a late inventory gets the latest
// kTagChangeHistoryDepth events from the writer, the rest the mapper republishes on restart.
constexpr QosProfile TagChangeQos() { return RecentHistoryProfile(kTagChangeHistoryDepth); }
// Requests and replies are each their own instance (keyed by client and request id) and are
// unregistered by their writer right after the write, so keep-last 1 loses nothing. Volatile:
// a reply to a client that is gone is of no use.
constexpr QosProfile InventoryRequestQos() { return DeepStreamProfile(1); }
constexpr QosProfile InventoryReplyQos() { return DeepStreamProfile(1); }
// A monitor that starts late still sees every live node's latest heartbeat.
constexpr QosProfile StatusQos() { return LatestValueProfile(); }

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_TOPICS_H_
