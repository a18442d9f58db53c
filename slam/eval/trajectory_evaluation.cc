#include "slam/eval/trajectory_evaluation.h"

#include <cassert>
#include <unordered_map>

#include "slam/eval/rigid_alignment.h"

namespace tagfleet::slam {
namespace {

// Matched nodes of one robot: estimate and interpolated ground truth at the same stamps.
struct Matches {
  std::vector<double> stamps_s;
  std::vector<Pose2> estimate;
  std::vector<Pose2> truth;
  std::vector<Eigen::Vector2d> estimate_xy;
  std::vector<Eigen::Vector2d> truth_xy;
};

Matches Match(const Trajectory& estimate, const Trajectory& truth, size_t& skipped) {
  Matches m;
  for (size_t i = 0; i < estimate.size(); ++i) {
    const double t = estimate.stamps_s[i];
    if (!truth.Covers(t)) {
      ++skipped;
      continue;
    }
    const Pose2 gt = truth.At(t);
    m.stamps_s.push_back(t);
    m.estimate.push_back(estimate.poses[i]);
    m.truth.push_back(gt);
    m.estimate_xy.push_back(estimate.poses[i].translation());
    m.truth_xy.push_back(gt.translation());
  }
  return m;
}

// Residuals of the matched nodes after applying `alignment` to the estimate.
void Residuals(const Matches& m, const Pose2& alignment, std::vector<double>& position_m,
               std::vector<double>& heading_rad) {
  for (size_t i = 0; i < m.estimate.size(); ++i) {
    const Pose2 aligned = alignment * m.estimate[i];
    position_m.push_back((aligned.translation() - m.truth[i].translation()).norm());
    heading_rad.push_back(WrapAngle(aligned.theta_rad - m.truth[i].theta_rad));
  }
}

}  // namespace

FleetEvaluation EvaluateTrajectories(std::span<const RobotTrajectory> estimates,
                                     std::span<const RobotTrajectory> ground_truth) {
  std::unordered_map<std::string, const Trajectory*> truth_of;
  for (const auto& gt : ground_truth) truth_of.emplace(gt.robot, &gt.trajectory);

  FleetEvaluation fleet;
  std::vector<Matches> matches(estimates.size());
  std::vector<double> pooled_m, pooled_rad;
  std::vector<Eigen::Vector2d> all_estimate_xy, all_truth_xy;
  for (size_t r = 0; r < estimates.size(); ++r) {
    RobotEvaluation eval;
    eval.robot = estimates[r].robot;
    const auto truth = truth_of.find(eval.robot);
    if (truth == truth_of.end() || truth->second->empty()) {
      eval.num_skipped = estimates[r].trajectory.size();
    } else {
      eval.has_ground_truth = true;
      matches[r] = Match(estimates[r].trajectory, *truth->second, eval.num_skipped);
    }
    const Matches& m = matches[r];
    if (!m.estimate.empty()) {
      eval.alignment = AlignRigid2d(m.estimate_xy, m.truth_xy);
      std::vector<double> heading_rad;
      Residuals(m, eval.alignment, eval.residuals_m, heading_rad);
      eval.stats = ComputeErrorStats(eval.residuals_m, heading_rad);
      eval.stamps_s = m.stamps_s;
      pooled_m.insert(pooled_m.end(), eval.residuals_m.begin(), eval.residuals_m.end());
      pooled_rad.insert(pooled_rad.end(), heading_rad.begin(), heading_rad.end());
      all_estimate_xy.insert(all_estimate_xy.end(), m.estimate_xy.begin(), m.estimate_xy.end());
      all_truth_xy.insert(all_truth_xy.end(), m.truth_xy.begin(), m.truth_xy.end());
    }
    fleet.num_skipped += eval.num_skipped;
    fleet.robots.push_back(std::move(eval));
  }
  fleet.pooled = ComputeErrorStats(pooled_m, pooled_rad);
  if (all_estimate_xy.empty()) return fleet;

  fleet.joint_alignment = AlignRigid2d(all_estimate_xy, all_truth_xy);
  std::vector<double> joint_m, joint_rad;
  for (size_t r = 0; r < estimates.size(); ++r) {
    std::vector<double> robot_m, robot_rad;
    Residuals(matches[r], fleet.joint_alignment, robot_m, robot_rad);
    fleet.robots[r].joint_stats = ComputeErrorStats(robot_m, robot_rad);
    joint_m.insert(joint_m.end(), robot_m.begin(), robot_m.end());
    joint_rad.insert(joint_rad.end(), robot_rad.begin(), robot_rad.end());
  }
  fleet.joint = ComputeErrorStats(joint_m, joint_rad);
  return fleet;
}

Trajectory SampleTrajectory(const Trajectory& trajectory, std::span<const double> stamps_s) {
  assert(!trajectory.empty());
  Trajectory sampled;
  sampled.stamps_s.assign(stamps_s.begin(), stamps_s.end());
  sampled.poses.reserve(stamps_s.size());
  for (double t : stamps_s) sampled.poses.push_back(trajectory.At(t));
  return sampled;
}

std::optional<Pose2> AlignTrajectory(const Trajectory& estimate, const Trajectory& ground_truth) {
  if (ground_truth.empty()) return std::nullopt;
  size_t skipped = 0;
  const Matches m = Match(estimate, ground_truth, skipped);
  if (m.estimate.empty()) return std::nullopt;
  return AlignRigid2d(m.estimate_xy, m.truth_xy);
}

}  // namespace tagfleet::slam
