#include "method/start_priors.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tagfleet::method {
namespace {

slam::Trajectory StraightOdometry() {
  slam::Trajectory odom;
  odom.stamps_s = {0.0, 1.0, 2.0};
  odom.poses = {slam::Pose2(0, 0, 0), slam::Pose2(1, 0, 0), slam::Pose2(2, 0, 0)};
  return odom;
}

TEST(StartPriorsTest, OneStartPoseMovesEveryRobotRigidly) {
  // r1 is docked at (10, 5) facing +y; odometry says it drove 1 m straight before its first
  // node, which the estimate put at (0.1, 0) in its own frame.
  std::map<std::string, slam::Trajectory> t;
  t["r1"].stamps_s = {1.0, 2.0};
  t["r1"].poses = {slam::Pose2(0.1, 0, 0), slam::Pose2(1.1, 0, 0)};
  t["r2"].stamps_s = {1.0};
  t["r2"].poses = {slam::Pose2(0.1, 2, M_PI / 2)};
  const std::map<std::string, slam::Trajectory> odom = {{"r1", StraightOdometry()}};
  const std::vector<io::StartPose> starts = {{"r1", slam::Pose2(10, 5, M_PI / 2)}};
  StatusOr<double> left = MoveToStartPoses(starts, odom, t);
  ASSERT_TRUE(left.ok()) << left.status().ToString();
  EXPECT_EQ(*left, 0.0);
  EXPECT_TRUE(slam::ApproxEqual(t["r1"].poses[0], slam::Pose2(10, 6, M_PI / 2), 1e-12, 1e-12));
  EXPECT_TRUE(slam::ApproxEqual(t["r1"].poses[1], slam::Pose2(10, 7, M_PI / 2), 1e-12, 1e-12));
  EXPECT_TRUE(slam::ApproxEqual(t["r2"].poses[0], slam::Pose2(8, 6, M_PI), 1e-12, 1e-12));
}

TEST(StartPriorsTest, SeveralStartPosesAreFittedTogether) {
  // Two robots whose estimate is the truth turned by 90 degrees and shifted: the fit recovers the
  // truth exactly from the two positions, headings included.
  const slam::Pose2 truth_from_estimate(3, -2, M_PI / 2);
  const slam::Pose2 dock1(0, 0, 0), dock2(4, 0, M_PI);
  std::map<std::string, slam::Trajectory> t;
  t["r1"].stamps_s = {0.0};
  t["r1"].poses = {truth_from_estimate.Inverse() * dock1};
  t["r2"].stamps_s = {0.0};
  t["r2"].poses = {truth_from_estimate.Inverse() * dock2};
  const std::map<std::string, slam::Trajectory> odom = {{"r1", StraightOdometry()},
                                                        {"r2", StraightOdometry()}};
  const std::vector<io::StartPose> starts = {{"r1", dock1}, {"r2", dock2}};
  StatusOr<double> left = MoveToStartPoses(starts, odom, t);
  ASSERT_TRUE(left.ok()) << left.status().ToString();
  EXPECT_LT(*left, 1e-9);
  EXPECT_TRUE(slam::ApproxEqual(t["r1"].poses[0], dock1, 1e-9, 1e-9));
  EXPECT_TRUE(slam::ApproxEqual(t["r2"].poses[0], dock2, 1e-9, 1e-9));

  // Start poses 1 m further apart than the estimate says: the fit splits the difference.
  t["r1"].poses = {dock1};
  t["r2"].poses = {dock2};
  const std::vector<io::StartPose> off = {{"r1", dock1}, {"r2", slam::Pose2(5, 0, M_PI)}};
  left = MoveToStartPoses(off, odom, t);
  ASSERT_TRUE(left.ok());
  EXPECT_NEAR(*left, 0.5, 1e-9);
}

TEST(StartPriorsTest, MissingRobotsAndBadPriorsAreRefused) {
  std::map<std::string, slam::Trajectory> t;
  t["r1"].stamps_s = {1.0};
  t["r1"].poses = {slam::Pose2()};
  const std::map<std::string, slam::Trajectory> odom = {{"r1", StraightOdometry()}};
  const std::vector<io::StartPose> r9 = {{"r9", slam::Pose2()}};
  EXPECT_FALSE(MoveToStartPoses(r9, odom, t).ok());
  const std::vector<io::StartPose> r1 = {{"r1", slam::Pose2()}};
  EXPECT_FALSE(MoveToStartPoses(r1, {}, t).ok());

  const std::vector<std::string> robots = {"r1", "r2"};
  EXPECT_TRUE(CheckStartPoseRobots(r1, robots).ok());
  const Status missing = CheckStartPoseRobots(r9, robots);
  EXPECT_EQ(missing.message(), "has no robot 'r9' (robots: r1, r2)");

  StartPriors twice;
  twice.poses = {{"r1", slam::Pose2()}, {"r1", slam::Pose2(1, 0, 0)}};
  EXPECT_FALSE(twice.Validate().ok());
  StartPriors zero;
  zero.sigma_m = 0.0;
  EXPECT_FALSE(zero.Validate().ok());
  EXPECT_TRUE(StartPriors{}.Validate().ok());
}

TEST(StartPriorsTest, ParsesEveryTextOrNamesTheBadOne) {
  const std::vector<std::string> good = {"r1=1,2,0.5", "r2=-3,4,0"};
  StatusOr<std::vector<io::StartPose>> parsed = ParseStartPoses(good);
  ASSERT_TRUE(parsed.ok());
  ASSERT_EQ(parsed->size(), 2u);
  EXPECT_EQ((*parsed)[1].robot, "r2");
  EXPECT_DOUBLE_EQ((*parsed)[1].pose.x_m, -3.0);
  const std::vector<std::string> bad = {"r1=1,2,0.5", "r2=1,2"};
  parsed = ParseStartPoses(bad);
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.status().message().find("r2=1,2"), std::string::npos)
      << parsed.status().message();
}

}  // namespace
}  // namespace tagfleet::method
