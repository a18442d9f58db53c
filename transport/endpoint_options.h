#ifndef TAGFLEET_TRANSPORT_ENDPOINT_OPTIONS_H_
#define TAGFLEET_TRANSPORT_ENDPOINT_OPTIONS_H_

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "slam/core/tag_dictionary.h"
#include "transport/rejection.h"

namespace tagfleet::transport {

struct PublisherOptions {
  // DDS partition; publishers and subscribers see each other only within the same one.
  std::string partition;
  // InquiryMsg and OdometryMsg only (required there): the robot this publisher speaks for. Its
  // writer is in that robot's partition, RobotPartition(partition, robot) (robot_partition.h),
  // and Write refuses another robot's message.
  // StatusMsg: set for an agent (its robot's partition; Write takes only the heartbeat of
  // AgentNodeName(robot), kind agent), empty for every other node (the plain partition; Write
  // refuses an agent's heartbeat).
  std::string robot;
  // InquiryMsg only (required there): turns tag indices into EPCs. Must outlive the publisher;
  // read during Write.
  const slam::TagDictionary* dictionary = nullptr;
};

struct SubscriberOptions {
  // For InquiryMsg and OdometryMsg the reader takes every robot's partition under this one
  // (RobotPartitionPattern) and refuses, as kRobotMismatch, a sample whose writer is not in the
  // partition of the robot the sample names. For StatusMsg it takes this one and every robot's,
  // and refuses, as kRobotMismatch, a heartbeat its writer may not publish
  // (WriterMayPublishHeartbeat: an agent's only from its robot's partition, any other node's
  // only from outside every robot's).
  std::string partition;
  // InquiryMsg only (required there): the antennas this receiver accepts, in the order of the
  // received fingerprints' count lists; any other antenna name is rejected.
  std::vector<std::string> known_antennas;
  // InquiryMsg only (required there): received EPCs are interned here. Must outlive the
  // subscriber; written during Take.
  slam::TagDictionary* dictionary = nullptr;
  // InquiryMsg only, optional: asked for every inquiry that passed every other check, before its
  // EPCs are interned, with the number of them `dictionary` does not hold yet. A rejection drops
  // the sample (counted under its reason) and interns nothing, so a robot over its budget
  // cannot grow the dictionary. Called on the thread that takes.
  std::function<CheckResult(std::string_view robot, size_t new_tags)> admit_inquiry;
  // Inventory requests and replies only: when set, samples of other clients are skipped
  // (neither returned nor counted as rejects), e.g. replies meant for other clients.
  std::string only_client_id;
  ValidationLimits limits;
  // Inquiry and odometry only: a sample whose seq is not above the last accepted one of its robot
  // (a resend) is passed through instead of being dropped as kStaleSeq, and the stamp check is
  // skipped for it; it is counted in Subscriber::passed_backwards(). For a receiver that orders
  // and deduplicates by seq itself, such as the mapper, whose robots number odometry and
  // inquiries in one seq space and resend what it has not acknowledged.
  bool pass_backwards_seq = false;
  // At most one log line per reject reason per interval.
  std::chrono::milliseconds log_interval{1000};
  // Subscriber::senders() names the participant that wrote each message Take returned, e.g. so
  // that an inventory keys its fairness on the (authenticated) participant rather than on the
  // client id a caller chooses. Also counts each sender's open instances
  // (Subscriber::open_instances).
  bool record_senders = false;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_ENDPOINT_OPTIONS_H_
