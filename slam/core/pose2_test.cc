#include "slam/core/pose2.h"

#include <gtest/gtest.h>

#include <random>

namespace tagfleet::slam {
namespace {

Pose2 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-50.0, 50.0), ang(-M_PI, M_PI);
  return Pose2(pos(rng), pos(rng), ang(rng));
}

TEST(WrapAngleTest, RangeIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(2 * M_PI + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-2 * M_PI - 0.25), -0.25, 1e-12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = any(rng);
    const double w = WrapAngle(a);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
    EXPECT_NEAR(std::remainder(a - w, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(Pose2Test, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(rng);
    EXPECT_TRUE(ApproxEqual(a * a.Inverse(), Pose2::Identity(), 1e-9, 1e-12));
    EXPECT_TRUE(ApproxEqual(a.Inverse() * a, Pose2::Identity(), 1e-9, 1e-12));
  }
}

TEST(Pose2Test, ComposeIsAssociative) {
  std::mt19937 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(rng), b = RandomPose(rng), c = RandomPose(rng);
    EXPECT_TRUE(ApproxEqual((a * b) * c, a * (b * c), 1e-9, 1e-12));
  }
}

TEST(Pose2Test, BetweenRecoversRelativePose) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(rng), d = RandomPose(rng);
    const Pose2 b = a * d;
    EXPECT_TRUE(ApproxEqual(a.Between(b), d, 1e-9, 1e-12));
  }
}

TEST(Pose2Test, TransformPointMatchesMatrixForm) {
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = RandomPose(rng);
    const Eigen::Vector2d p(1.5, -2.0);
    const Eigen::Vector2d expected = a.rotation() * p + a.translation();
    EXPECT_TRUE(a.TransformPoint(p).isApprox(expected, 1e-12));
    // Composing then transforming equals transforming twice.
    const Pose2 b = RandomPose(rng);
    EXPECT_TRUE((a * b).TransformPoint(p).isApprox(a.TransformPoint(b.TransformPoint(p)), 1e-9));
  }
}

TEST(Pose2Test, KnownComposition) {
  const Pose2 a(1.0, 2.0, M_PI / 2);
  const Pose2 b(3.0, 0.0, M_PI / 2);
  EXPECT_TRUE(ApproxEqual(a * b, Pose2(1.0, 5.0, M_PI), 1e-12, 1e-12));
}

TEST(InterpolateTest, EndpointsAndShortestArc) {
  const Pose2 a(0.0, 0.0, 3.0), b(2.0, 4.0, -3.0);
  EXPECT_TRUE(ApproxEqual(Interpolate(a, b, 0.0), a));
  EXPECT_TRUE(ApproxEqual(Interpolate(a, b, 1.0), b, 1e-12, 1e-12));
  const Pose2 mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(mid.x_m, 1.0, 1e-12);
  EXPECT_NEAR(mid.y_m, 2.0, 1e-12);
  // The short way from 3.0 to -3.0 passes through pi, not 0.
  EXPECT_NEAR(std::abs(mid.theta_rad), M_PI, 1e-9);
}

}  // namespace
}  // namespace tagfleet::slam
