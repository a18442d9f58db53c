#ifndef TAGFLEET_IO_START_POSE_H_
#define TAGFLEET_IO_START_POSE_H_

#include <string>
#include <string_view>

#include "common/status.h"
#include "slam/core/pose2.h"

namespace tagfleet::io {

// A robot's known map pose at its first odometry sample (e.g. its docking station), as the
// mapper's, evaluate's and map-tags' --start-pose give it.
struct StartPose {
  std::string robot;
  slam::Pose2 pose;
};

// "ROBOT=X,Y,THETA" (metres, metres, radians): a valid robot id (common/identifier.h) and three
// finite numbers; errors quote the text and say what is wrong.
[[nodiscard]] StatusOr<StartPose> ParseStartPose(std::string_view text);
std::string FormatStartPose(const StartPose& start);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_START_POSE_H_
