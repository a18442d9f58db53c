#ifndef TAGFLEET_METHOD_TRAJECTORY_INPUTS_H_
#define TAGFLEET_METHOD_TRAJECTORY_INPUTS_H_

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/eval/trajectory_evaluation.h"

namespace tagfleet::method {

// Each robot's odometry at its inquiry stamps (the graph's nodes), in that robot's own odom
// frame. Robots without inquiries get an empty trajectory.
std::vector<slam::RobotTrajectory> OdometryAtInquiries(const io::Dataset& dataset);

// Each robot's ground truth (robots without ground truth are left out).
std::vector<slam::RobotTrajectory> GroundTruthTrajectories(const io::Dataset& dataset);

// Each robot's full odometry.
std::vector<slam::RobotTrajectory> OdometryTrajectories(const io::Dataset& dataset);

// An estimated.csv (the odometry.csv columns, map frame) as one trajectory per robot, robots in
// order of first appearance.
[[nodiscard]] StatusOr<std::vector<slam::RobotTrajectory>> ReadEstimatedTrajectories(
    const std::filesystem::path& path);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_TRAJECTORY_INPUTS_H_
