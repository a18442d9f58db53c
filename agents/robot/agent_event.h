#ifndef TAGFLEET_AGENTS_ROBOT_AGENT_EVENT_H_
#define TAGFLEET_AGENTS_ROBOT_AGENT_EVENT_H_

#include <variant>

#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"

namespace tagfleet::agent {

// One thing a robot reports: an odometry pose (odom frame) or a reader inquiry.
struct OdometryEvent {
  double stamp_s = 0.0;
  slam::Pose2 pose;
};
struct InquiryEvent {
  slam::Inquiry inquiry;  // robot, stamp_s, fingerprint (tag indices of the source's dictionary)
};

// An event with the time at which the robot can publish it. An inquiry's release time is the
// stamp of the first odometry sample at or after it: the protocol wants the odometry that covers
// an inquiry's stamp published before the inquiry, so that the mapper can interpolate the pose
// at which the inquiry was made the moment it arrives.
struct AgentEvent {
  double release_s = 0.0;
  std::variant<OdometryEvent, InquiryEvent> payload;

  bool is_inquiry() const { return std::holds_alternative<InquiryEvent>(payload); }
  double stamp_s() const {
    return is_inquiry() ? std::get<InquiryEvent>(payload).inquiry.stamp_s
                        : std::get<OdometryEvent>(payload).stamp_s;
  }
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_AGENT_EVENT_H_
