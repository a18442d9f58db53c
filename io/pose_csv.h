#ifndef TAGFLEET_IO_POSE_CSV_H_
#define TAGFLEET_IO_POSE_CSV_H_

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/core/odometry.h"

namespace tagfleet::io {

// robot,t,x,y,theta files (s, m, rad): odometry.csv (each robot's odom frame), ground_truth.csv
// and estimated trajectories (map frame). Per robot, t strictly increases down the file; robots
// may be interleaved. The result is grouped by robot (order of first appearance), each by stamp;
// `lines`, if given, receives each returned pose's line number.
[[nodiscard]] StatusOr<std::vector<slam::StampedPose>> ParsePoseCsv(
    std::string_view text, const std::string& file_name, std::vector<int>* lines = nullptr);
// Header plus one row per pose, in the order given; numbers in shortest round-trip form.
std::string FormatPoseCsv(const std::vector<slam::StampedPose>& poses);

[[nodiscard]] StatusOr<std::vector<slam::StampedPose>> ReadPoseCsvFile(
    const std::filesystem::path& path);
// Validates (ids, finite values, no repeated stamp), sorts by robot then stamp and writes.
[[nodiscard]] Status WritePoseCsvFile(const std::filesystem::path& path,
                                      std::vector<slam::StampedPose> poses);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_POSE_CSV_H_
