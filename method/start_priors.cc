#include "method/start_priors.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>

#include "slam/eval/rigid_alignment.h"

namespace tagfleet::method {

Status StartPriors::Validate() const {
  std::set<std::string> robots;
  for (const io::StartPose& s : poses) {
    if (!robots.insert(s.robot).second)
      return InvalidArgumentError(fmt::format("--start-pose: robot '{}' given twice", s.robot));
  }
  if (!(sigma_m > 0.0) || !std::isfinite(sigma_m))
    return InvalidArgumentError("--start-sigma-m must be > 0");
  if (!(sigma_rad > 0.0) || !std::isfinite(sigma_rad))
    return InvalidArgumentError("--start-sigma-rad must be > 0");
  return Status::Ok();
}

StatusOr<std::vector<io::StartPose>> ParseStartPoses(std::span<const std::string> texts) {
  std::vector<io::StartPose> out;
  for (const std::string& text : texts) {
    TAGFLEET_ASSIGN_OR_RETURN(io::StartPose p, io::ParseStartPose(text));
    out.push_back(std::move(p));
  }
  return out;
}

Status CheckStartPoseRobots(std::span<const io::StartPose> poses,
                            std::span<const std::string> robots) {
  for (const io::StartPose& p : poses) {
    if (std::find(robots.begin(), robots.end(), p.robot) == robots.end())
      return InvalidArgumentError(
          fmt::format("has no robot '{}' (robots: {})", p.robot, fmt::join(robots, ", ")));
  }
  return Status::Ok();
}

Status SetStartPriors(const StartPriors& priors, slam::MappingPipeline& pipeline) {
  TAGFLEET_RETURN_IF_ERROR(priors.Validate());
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information(0, 0) = information(1, 1) = 1.0 / (priors.sigma_m * priors.sigma_m);
  information(2, 2) = 1.0 / (priors.sigma_rad * priors.sigma_rad);
  for (const io::StartPose& s : priors.poses)
    TAGFLEET_RETURN_IF_ERROR(pipeline.SetStartPose(s.robot, s.pose, information));
  return Status::Ok();
}

StatusOr<double> MoveToStartPoses(std::span<const io::StartPose> starts,
                                  const std::map<std::string, slam::Trajectory>& odometry,
                                  std::map<std::string, slam::Trajectory>& trajectories) {
  if (starts.empty()) return 0.0;
  std::vector<slam::Pose2> planned, own;
  for (const io::StartPose& start : starts) {
    const auto it = trajectories.find(start.robot);
    if (it == trajectories.end() || it->second.poses.empty())
      return InvalidArgumentError("start pose: robot '" + start.robot + "' has no trajectory");
    const auto odo = odometry.find(start.robot);
    if (odo == odometry.end() || odo->second.empty())
      return InvalidArgumentError("start pose: robot '" + start.robot + "' has no odometry");
    const slam::Trajectory& t = it->second;
    const slam::Trajectory& o = odo->second;
    const double first = t.stamps_s.empty() ? o.stamps_s.front() : t.stamps_s.front();
    planned.push_back(start.pose * o.poses.front().Between(o.At(first)));
    own.push_back(t.poses.front());
  }
  slam::Pose2 move = planned.front() * own.front().Inverse();
  if (starts.size() > 1) {
    std::vector<Eigen::Vector2d> source, target;
    for (size_t i = 0; i < own.size(); ++i) {
      source.emplace_back(own[i].x_m, own[i].y_m);
      target.emplace_back(planned[i].x_m, planned[i].y_m);
    }
    move = slam::AlignRigid2d(source, target);
  }
  for (auto& [robot, t] : trajectories)
    for (slam::Pose2& p : t.poses) p = move * p;
  double worst = 0.0;
  for (size_t i = 0; i < own.size(); ++i) {
    const slam::Pose2 moved = move * own[i];
    worst = std::max(worst, std::hypot(moved.x_m - planned[i].x_m, moved.y_m - planned[i].y_m));
  }
  return worst;
}

}  // namespace tagfleet::method
