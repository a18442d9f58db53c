#ifndef TAGFLEET_IO_TUM_TRAJECTORY_H_
#define TAGFLEET_IO_TUM_TRAJECTORY_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/core/odometry.h"

namespace tagfleet::io {

// The TUM RGB-D benchmark's trajectory format, as evo and the TUM tools read it: one pose per
// line, "timestamp tx ty tz qx qy qz qw" separated by single spaces, seconds and metres, the
// orientation a unit quaternion (Hamilton, w last). A planar pose (x, y, θ) is
// (x, y, 0, 0, 0, sin θ/2, cos θ/2). One file holds one trajectory.

// One robot's poses (all with the same robot id, stamps strictly increasing), with a '#' header
// line naming the robot and the columns.
std::string FormatTum(const std::vector<slam::StampedPose>& poses);
// Parses a TUM file of a planar trajectory into poses of `robot`: θ from the quaternion's yaw.
// Comment lines start with '#'. Refuses (file:line and why) a line without 8 numbers, a
// non-unit quaternion (|q| off 1 by more than 1e-6), a non-planar pose (tz, qx or qy not 0 to
// 1e-9) and a stamp not above the previous one.
[[nodiscard]] StatusOr<std::vector<slam::StampedPose>> ParseTum(std::string_view text,
                                                                const std::string& file_name,
                                                                const std::string& robot);

// One file per robot, DIR/<robot>.tum (DIR created if missing), each written atomically; poses
// of several robots in any order. Returns the files written, in robot order.
[[nodiscard]] StatusOr<std::vector<std::filesystem::path>> WriteTumFiles(
    const std::filesystem::path& dir, std::vector<slam::StampedPose> poses);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TUM_TRAJECTORY_H_
