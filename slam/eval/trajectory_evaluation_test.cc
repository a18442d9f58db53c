#include "slam/eval/trajectory_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace tagfleet::slam {
namespace {

// A rounded-rectangle loop sampled every 0.5 s for 120 s, like a robot circling a rack.
Trajectory LoopTruth(double phase_rad) {
  Trajectory t;
  for (int i = 0; i <= 240; ++i) {
    const double s = 0.5 * i;
    const double a = phase_rad + 2.0 * std::numbers::pi * s / 120.0;
    t.stamps_s.push_back(s);
    t.poses.emplace_back(10.0 * std::cos(a), 4.0 * std::sin(a), a + std::numbers::pi / 2);
  }
  return t;
}

// Nodes at stamps between the ground-truth samples: ground truth moved rigidly by `motion`.
Trajectory MovedNodes(const Trajectory& truth, const Pose2& motion, double first_s, double last_s,
                      double step_s) {
  Trajectory nodes;
  for (double s = first_s; s <= last_s; s += step_s) {
    nodes.stamps_s.push_back(s);
    nodes.poses.push_back(motion * truth.At(s));
  }
  return nodes;
}

// Four nodes on a straight line at x = -3, -1, 1, 3 with lateral errors +e, -e, -e, +e: the
// errors sum to zero and have no moment about the centroid, so the best alignment is the
// identity and every node's residual is exactly e.
constexpr double kLateralError_m = 0.2;

Trajectory StraightTruth() {
  Trajectory t;
  for (int i = 0; i <= 8; ++i) {
    t.stamps_s.push_back(i);
    t.poses.emplace_back(-4.0 + i, 0.0, 0.0);
  }
  return t;
}

Trajectory StraightEstimate() {
  Trajectory e;
  const double sign[] = {1.0, -1.0, -1.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    e.stamps_s.push_back(1.0 + 2.0 * i);
    e.poses.emplace_back(-3.0 + 2.0 * i, sign[i] * kLateralError_m, 0.0);
  }
  return e;
}

TEST(EvaluateTrajectoriesTest, RigidlyMovedEstimateHasZeroError) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> offset(-50.0, 50.0);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int trial = 0; trial < 50; ++trial) {
    const Trajectory truth = LoopTruth(0.1 * trial);
    const Pose2 motion(offset(rng), offset(rng), angle(rng));
    const std::vector<RobotTrajectory> est = {{"r1", MovedNodes(truth, motion, 0.25, 119.8, 0.7)}};
    const std::vector<RobotTrajectory> gt = {{"r1", truth}};
    const FleetEvaluation e = EvaluateTrajectories(est, gt);
    ASSERT_EQ(e.robots.size(), 1u);
    EXPECT_EQ(e.robots[0].stats.num_nodes, est[0].trajectory.size());
    EXPECT_EQ(e.num_skipped, 0u);
    EXPECT_LT(e.robots[0].stats.max_m, 1e-9);
    EXPECT_LT(e.robots[0].stats.heading_mean_abs_rad, 1e-9);
    EXPECT_TRUE(ApproxEqual(e.robots[0].alignment, motion.Inverse(), 1e-9, 1e-12));
    EXPECT_LT(e.joint.max_m, 1e-9);
  }
}

TEST(EvaluateTrajectoriesTest, SymmetricLateralErrorGivesExactMean) {
  const std::vector<RobotTrajectory> est = {{"r1", StraightEstimate()}};
  const std::vector<RobotTrajectory> gt = {{"r1", StraightTruth()}};
  const FleetEvaluation e = EvaluateTrajectories(est, gt);
  const ErrorStats& s = e.robots[0].stats;
  EXPECT_EQ(s.num_nodes, 4u);
  EXPECT_NEAR(s.mean_m, kLateralError_m, 1e-12);
  EXPECT_NEAR(s.rmse_m, kLateralError_m, 1e-12);
  EXPECT_NEAR(s.max_m, kLateralError_m, 1e-12);
  EXPECT_TRUE(ApproxEqual(e.robots[0].alignment, Pose2::Identity(), 1e-12, 1e-12));
}

TEST(EvaluateTrajectoriesTest, PerRobotAlignmentIgnoresFrameOffsetsButJointDoesNot) {
  const Trajectory truth_a = LoopTruth(0.0);
  const Trajectory truth_b = LoopTruth(1.5);
  const std::vector<RobotTrajectory> gt = {{"a", truth_a}, {"b", truth_b}};
  // Each robot in its own unrelated frame, as raw odometry is.
  const std::vector<RobotTrajectory> separate = {
      {"a", MovedNodes(truth_a, Pose2(3.0, -2.0, 0.4), 0.0, 120.0, 1.0)},
      {"b", MovedNodes(truth_b, Pose2(-7.0, 5.0, -1.1), 0.0, 120.0, 1.0)}};
  const FleetEvaluation e = EvaluateTrajectories(separate, gt);
  EXPECT_LT(e.robots[0].stats.max_m, 1e-9);
  EXPECT_LT(e.robots[1].stats.max_m, 1e-9);
  EXPECT_LT(e.pooled.max_m, 1e-9);
  EXPECT_EQ(e.pooled.num_nodes, 242u);
  EXPECT_GT(e.joint.mean_m, 1.0);
  EXPECT_EQ(e.joint.num_nodes, 242u);
  EXPECT_GT(e.robots[0].joint_stats.mean_m, 0.5);

  // One common frame, as a merged map has: the joint alignment is exact too.
  const Pose2 common(12.0, 1.0, 2.0);
  const std::vector<RobotTrajectory> merged = {{"a", MovedNodes(truth_a, common, 0.0, 120.0, 1.0)},
                                               {"b", MovedNodes(truth_b, common, 0.0, 120.0, 1.0)}};
  const FleetEvaluation m = EvaluateTrajectories(merged, gt);
  EXPECT_LT(m.joint.max_m, 1e-9);
  EXPECT_TRUE(ApproxEqual(m.joint_alignment, common.Inverse(), 1e-9, 1e-12));
}

TEST(EvaluateTrajectoriesTest, PooledWeightsEveryNodeOnce) {
  const Trajectory truth = LoopTruth(0.0);
  const std::vector<RobotTrajectory> gt = {{"noisy", StraightTruth()}, {"exact", truth}};
  const std::vector<RobotTrajectory> est = {
      {"noisy", StraightEstimate()},
      {"exact", MovedNodes(truth, Pose2(1.0, 1.0, 1.0), 0.0, 11.0, 1.0)}};
  const FleetEvaluation e = EvaluateTrajectories(est, gt);
  ASSERT_EQ(e.robots[1].stats.num_nodes, 12u);
  EXPECT_EQ(e.pooled.num_nodes, 16u);
  EXPECT_NEAR(e.pooled.mean_m, 4.0 * kLateralError_m / 16.0, 1e-9);
  EXPECT_NEAR(e.pooled.max_m, kLateralError_m, 1e-9);
}

TEST(EvaluateTrajectoriesTest, StampsOutsideGroundTruthAreSkippedAndCounted) {
  const Trajectory truth = LoopTruth(0.0);                                  // Covers 0 .. 120 s.
  Trajectory est = MovedNodes(truth, Pose2::Identity(), 0.0, 120.0, 10.0);  // 13 nodes.
  est.stamps_s.insert(est.stamps_s.begin(), -5.0);
  est.poses.insert(est.poses.begin(), Pose2(100.0, 100.0, 0.0));
  est.stamps_s.push_back(130.0);
  est.poses.push_back(Pose2(-100.0, 100.0, 0.0));
  const std::vector<RobotTrajectory> gt = {{"r1", truth}};
  const FleetEvaluation e = EvaluateTrajectories(std::vector<RobotTrajectory>{{"r1", est}}, gt);
  EXPECT_EQ(e.robots[0].num_skipped, 2u);
  EXPECT_EQ(e.num_skipped, 2u);
  EXPECT_EQ(e.robots[0].stats.num_nodes, 13u);
  EXPECT_LT(e.robots[0].stats.max_m, 1e-9);
  EXPECT_EQ(e.robots[0].stamps_s.front(), 0.0);
}

TEST(EvaluateTrajectoriesTest, RobotWithoutGroundTruthIsReportedNotScored) {
  const Trajectory truth = LoopTruth(0.0);
  const std::vector<RobotTrajectory> gt = {{"r1", truth}};
  const std::vector<RobotTrajectory> est = {
      {"r1", MovedNodes(truth, Pose2::Identity(), 0.0, 100.0, 10.0)},
      {"ghost", MovedNodes(truth, Pose2(5.0, 5.0, 0.0), 0.0, 30.0, 10.0)}};
  const FleetEvaluation e = EvaluateTrajectories(est, gt);
  ASSERT_EQ(e.robots.size(), 2u);
  EXPECT_TRUE(e.robots[0].has_ground_truth);
  EXPECT_FALSE(e.robots[1].has_ground_truth);
  EXPECT_EQ(e.robots[1].num_skipped, 4u);
  EXPECT_EQ(e.robots[1].stats.num_nodes, 0u);
  EXPECT_EQ(e.pooled.num_nodes, 11u);
  EXPECT_EQ(e.joint.num_nodes, 11u);
}

TEST(EvaluateTrajectoriesTest, NoOverlapGivesEmptyStats) {
  const std::vector<RobotTrajectory> gt = {{"r1", StraightTruth()}};
  Trajectory late;
  late.stamps_s = {50.0, 51.0};
  late.poses = {Pose2(), Pose2(1.0, 0.0, 0.0)};
  const FleetEvaluation e = EvaluateTrajectories(std::vector<RobotTrajectory>{{"r1", late}}, gt);
  EXPECT_EQ(e.pooled.num_nodes, 0u);
  EXPECT_EQ(e.joint.num_nodes, 0u);
  EXPECT_EQ(e.num_skipped, 2u);
}

TEST(SampleTrajectoryTest, MatchesInterpolation) {
  const Trajectory truth = LoopTruth(0.3);
  const std::vector<double> stamps = {0.0, 0.1, 17.25, 60.0, 119.99};
  const Trajectory s = SampleTrajectory(truth, stamps);
  ASSERT_EQ(s.size(), stamps.size());
  for (size_t i = 0; i < stamps.size(); ++i) {
    EXPECT_EQ(s.stamps_s[i], stamps[i]);
    EXPECT_TRUE(ApproxEqual(s.poses[i], truth.At(stamps[i]), 0.0, 0.0));
  }
}

TEST(AlignTrajectoryTest, RecoversFrameOffsetOrNothing) {
  const Trajectory truth = LoopTruth(0.0);
  const Pose2 motion(4.0, -1.0, 0.7);
  const auto found = AlignTrajectory(MovedNodes(truth, motion, 0.0, 120.0, 3.0), truth);
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(ApproxEqual(*found, motion.Inverse(), 1e-9, 1e-12));
  EXPECT_FALSE(AlignTrajectory(truth, Trajectory{}).has_value());
}

}  // namespace
}  // namespace tagfleet::slam
