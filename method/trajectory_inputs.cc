#include "method/trajectory_inputs.h"

#include "io/pose_csv.h"
#include "io/robot_order.h"

namespace tagfleet::method {
namespace {

// Poses grouped by robot (as ReadPoseCsvFile and ReadDataset return them) as trajectories.
std::vector<slam::RobotTrajectory> Group(const std::vector<slam::StampedPose>& poses) {
  std::vector<slam::RobotTrajectory> out;
  for (const auto& p : poses) {
    if (out.empty() || out.back().robot != p.robot) out.push_back({p.robot, {}});
    out.back().trajectory.stamps_s.push_back(p.stamp_s);
    out.back().trajectory.poses.push_back(p.pose);
  }
  return out;
}

}  // namespace

std::vector<slam::RobotTrajectory> OdometryAtInquiries(const io::Dataset& dataset) {
  std::vector<slam::RobotTrajectory> out;
  for (const auto& robot : dataset.Robots()) {
    const slam::Trajectory odometry = dataset.OdometryOf(robot);
    std::vector<double> stamps;
    for (const auto* q : dataset.InquiriesOf(robot)) stamps.push_back(q->stamp_s);
    out.push_back(
        {robot, odometry.empty() ? slam::Trajectory{} : slam::SampleTrajectory(odometry, stamps)});
  }
  return out;
}

std::vector<slam::RobotTrajectory> GroundTruthTrajectories(const io::Dataset& dataset) {
  return Group(dataset.ground_truth);
}

std::vector<slam::RobotTrajectory> OdometryTrajectories(const io::Dataset& dataset) {
  return Group(dataset.odometry);
}

StatusOr<std::vector<slam::RobotTrajectory>> ReadEstimatedTrajectories(
    const std::filesystem::path& path) {
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<slam::StampedPose> poses, io::ReadPoseCsvFile(path));
  return Group(poses);
}

}  // namespace tagfleet::method
