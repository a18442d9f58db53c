#ifndef TAGFLEET_SLAM_EVAL_TRAJECTORY_EVALUATION_H_
#define TAGFLEET_SLAM_EVAL_TRAJECTORY_EVALUATION_H_

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slam/core/odometry.h"
#include "slam/core/pose2.h"
#include "slam/eval/error_stats.h"

namespace tagfleet::slam {

// One robot's poses: an estimate (one pose per graph node) or its ground truth.
struct RobotTrajectory {
  std::string robot;
  Trajectory trajectory;
};

// One robot's estimate scored against its ground truth at the estimate's own stamps.
struct RobotEvaluation {
  std::string robot;
  bool has_ground_truth = false;
  // Estimate stamps outside the ground truth's time span (all of them without ground truth).
  size_t num_skipped = 0;
  // The robot aligned on its own: maps the estimate's frame onto the ground truth's.
  Pose2 alignment;
  ErrorStats stats;
  // This robot's nodes under the fleet's joint alignment.
  ErrorStats joint_stats;
  // Per evaluated node (stamp order): stamp and Cartesian residual after `alignment`.
  std::vector<double> stamps_s;
  std::vector<double> residuals_m;
};

// A fleet's estimate scored three ways:
//  - per robot: each robot aligned on its own;
//  - pooled: the same per-robot alignments, all nodes' residuals pooled (each node counts once);
//  - joint: one alignment for all robots. This judges a merged fleet map, in which the robots'
//    trajectories must also be consistent with each other. For raw odometry, whose per-robot
//    frames are unrelated, only per-robot and pooled numbers mean anything.
struct FleetEvaluation {
  std::vector<RobotEvaluation> robots;  // In the order of the estimates.
  ErrorStats pooled;
  ErrorStats joint;
  Pose2 joint_alignment;
  size_t num_skipped = 0;
};

// Ground truth is interpolated at every estimate stamp it covers (Trajectory::At); stamps outside
// it are skipped and counted. Robots are matched by id.
FleetEvaluation EvaluateTrajectories(std::span<const RobotTrajectory> estimates,
                                     std::span<const RobotTrajectory> ground_truth);

// `trajectory` at each of `stamps_s` (interpolated; clamped outside its span), e.g. odometry at
// the inquiry stamps, where the graph's nodes sit. Requires a non-empty trajectory.
Trajectory SampleTrajectory(const Trajectory& trajectory, std::span<const double> stamps_s);

// The rigid motion that best maps `estimate` onto `ground_truth` at the estimate's stamps within
// the ground truth's span, or nullopt if there is no such stamp.
std::optional<Pose2> AlignTrajectory(const Trajectory& estimate, const Trajectory& ground_truth);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_EVAL_TRAJECTORY_EVALUATION_H_
