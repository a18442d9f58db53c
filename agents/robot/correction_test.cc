#include "agents/robot/correction.h"

#include <gtest/gtest.h>

#include <numbers>

#include "agents/robot/pacer.h"

namespace tagfleet::agent {
namespace {

TEST(CorrectionTest, IsCorrectedMinusOdometryAtTheSameStamp) {
  OdometryHistory h;
  h.Add(0.0, slam::Pose2(0, 0, 0));
  h.Add(1.0, slam::Pose2(1, 0, 0.2));
  transport::TrajectoryMsg t;
  t.graph_version = 3;
  t.latest_stamp_s = 0.5;
  t.latest_pose = slam::Pose2(0.7, 0.2, 3.0);
  const auto c = ComputeCorrection(t, h);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->odometry.x_m, 0.5, 1e-12);
  EXPECT_NEAR(c->dx_m, 0.2, 1e-12);
  EXPECT_NEAR(c->dy_m, 0.2, 1e-12);
  EXPECT_NEAR(c->dtheta_rad, 2.9, 1e-12);
  EXPECT_EQ(c->graph_version, 3u);
  EXPECT_EQ(FormatCorrection(*c, true), "dx=+0.200 m dy=+0.200 m dth=+166.16 deg");
}

TEST(CorrectionTest, AngleDifferenceIsWrapped) {
  OdometryHistory h;
  h.Add(0.0, slam::Pose2(0, 0, 3.1));
  transport::TrajectoryMsg t;
  t.latest_pose = slam::Pose2(0, 0, -3.1);
  const auto c = ComputeCorrection(t, h);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->dtheta_rad, 2 * std::numbers::pi - 6.2, 1e-12);
}

TEST(CorrectionTest, NothingWithoutOdometry) {
  EXPECT_FALSE(ComputeCorrection(transport::TrajectoryMsg{}, OdometryHistory{}).has_value());
}

TEST(OdometryHistoryTest, StaysBounded) {
  OdometryHistory h(10);
  for (int i = 0; i < 100; ++i) h.Add(i, slam::Pose2(i, 0, 0));
  EXPECT_LE(h.size(), 10u);
  EXPECT_NEAR(h.At(99)->x_m, 99.0, 1e-12);
}

TEST(PacerTest, MapsStreamTimeToWallTimeAtTheRate) {
  using Clock = Pacer::Clock;
  const Clock::time_point t0 = Clock::now();
  Pacer p(20.0);
  p.Start(t0, 100.0);
  EXPECT_TRUE(p.Due(100.0, t0));
  EXPECT_FALSE(p.Due(101.0, t0 + std::chrono::milliseconds(49)));
  EXPECT_TRUE(p.Due(101.0, t0 + std::chrono::milliseconds(50)));
  Pacer unpaced(0.0);
  unpaced.Start(t0, 0.0);
  EXPECT_TRUE(unpaced.Due(1.0e6, t0));
}

}  // namespace
}  // namespace tagfleet::agent
