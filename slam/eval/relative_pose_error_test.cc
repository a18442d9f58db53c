#include "slam/eval/relative_pose_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tagfleet::slam {
namespace {

// A 1 m-step drive along a closed rectangle, 10 s per metre.
Trajectory Rectangle() {
  Trajectory t;
  double x = 0, y = 0, th = 0;
  for (int k = 0; k < 60; ++k) {
    t.stamps_s.push_back(10.0 * k);
    t.poses.push_back({x, y, th});
    if (k % 15 == 14) th += M_PI / 2;
    x += std::cos(th);
    y += std::sin(th);
  }
  return t;
}

TEST(RelativePoseErrorTest, IsZeroForTheTruthInAnyFrame) {
  const Trajectory truth = Rectangle();
  Trajectory moved = truth;
  const Pose2 frame{12.0, -3.0, 2.0};
  for (Pose2& p : moved.poses) p = frame * p;
  const RelativePoseErrorStats s = ComputeRelativePoseError(moved, truth, 5.0);
  EXPECT_EQ(s.num_pairs, 55u);
  EXPECT_NEAR(s.translation_max_m, 0.0, 1e-9);
  EXPECT_NEAR(s.rotation_max_rad, 0.0, 1e-9);
}

TEST(RelativePoseErrorTest, MeasuresAScaleErrorPerDelta) {
  Trajectory truth, scaled;
  for (int k = 0; k < 21; ++k) {
    truth.stamps_s.push_back(k);
    truth.poses.push_back({1.0 * k, 0.0, 0.0});
    scaled.stamps_s.push_back(k);
    scaled.poses.push_back({1.1 * k, 0.0, 0.0});
  }
  const RelativePoseErrorStats s = ComputeRelativePoseError(scaled, truth, 5.0);
  // Pairs (i, i+5) for i = 0..15: each 5 m of travel is estimated 0.5 m too long.
  EXPECT_EQ(s.num_pairs, 16u);
  EXPECT_NEAR(s.translation_mean_m, 0.5, 1e-12);
  EXPECT_NEAR(s.translation_median_m, 0.5, 1e-12);
  EXPECT_NEAR(s.translation_rmse_m, 0.5, 1e-12);
  EXPECT_NEAR(s.rotation_mean_rad, 0.0, 1e-12);
}

TEST(RelativePoseErrorTest, MeasuresAHeadingErrorWhereItHappensOnly) {
  const Trajectory truth = Rectangle();
  // One 0.1 rad heading jump after node 30: only pairs that span it see 0.1 rad; pairs after it
  // are unaffected (the absolute error would grow for the rest of the run instead).
  Trajectory est = truth;
  const Pose2 kink{0.0, 0.0, 0.1};
  const Pose2 at = truth.poses[30];
  for (size_t k = 31; k < est.size(); ++k) est.poses[k] = at * kink * at.Between(truth.poses[k]);
  const RelativePoseErrorStats s = ComputeRelativePoseError(est, truth, 3.0);
  EXPECT_NEAR(s.rotation_max_rad, 0.1, 1e-9);
  // Pairs (i, i+3) spanning the kink: i = 28, 29, 30.
  EXPECT_NEAR(s.rotation_mean_rad * s.num_pairs, 0.3, 1e-9);
}

TEST(RelativePoseErrorTest, PoolsRobotsAndSkipsShortOrUncoveredRuns) {
  const Trajectory truth = Rectangle();
  Trajectory short_run;
  short_run.stamps_s = {0.0, 10.0};
  short_run.poses = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(ComputeRelativePoseError(short_run, truth, 5.0).num_pairs, 0u);
  Trajectory outside;
  outside.stamps_s = {1000.0, 1010.0};
  outside.poses = {{0, 0, 0}, {9, 0, 0}};
  EXPECT_EQ(ComputeRelativePoseError(outside, truth, 5.0).num_pairs, 0u);
  const RobotPair robots[] = {{&truth, &truth}, {&short_run, &truth}};
  EXPECT_EQ(ComputeRelativePoseError(robots, 5.0).num_pairs, 55u);
}

}  // namespace
}  // namespace tagfleet::slam
