#include "sim/odometry_noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/path_planner.h"
#include "sim/scenarios.h"
#include "sim/trajectory_generator.h"

namespace tagfleet::sim {
namespace {

std::vector<slam::Pose2> SupermarketTruth(uint64_t seed) {
  const ScenarioConfig c = *ScenarioByName("supermarket");
  Rng rng = MakeStream(seed, "test");
  LoopRouteSpec spec = c.loops;
  spec.length_m = 100.0;
  const Route route = PlanLoopRoute(c.layout.graph, 3, spec, rng);
  return GenerateTrajectory(route, c.motion, rng).poses;
}

// Straight drive of `length_m` along x in 1 cm steps.
std::vector<slam::Pose2> Straight(double length_m) {
  std::vector<slam::Pose2> poses;
  for (int i = 0; i <= static_cast<int>(length_m * 100); ++i) poses.emplace_back(0.01 * i, 0, 0);
  return poses;
}

TEST(OdometryNoiseTest, NoiseFreeOdometryIsGroundTruthInTheOdomFrame) {
  const std::vector<slam::Pose2> truth = SupermarketTruth(1);
  Rng rng = MakeStream(1, "odometry");
  const auto odom = IntegrateOdometry(truth, OdometryNoiseParams::NoiseFree(), OdometryBias(), rng);
  ASSERT_EQ(odom.size(), truth.size());
  const slam::Pose2 origin_inv = truth.front().Inverse();
  for (size_t k = 0; k < truth.size(); ++k) {
    ASSERT_TRUE(slam::ApproxEqual(odom[k], origin_inv * truth[k], 1e-6, 1e-8)) << k;
  }
}

TEST(OdometryNoiseTest, OdometryStartsAtIdentityAndDriftsWithNoise) {
  const std::vector<slam::Pose2> truth = SupermarketTruth(2);
  const ScenarioConfig c = *ScenarioByName("supermarket");
  Rng rng = MakeStream(2, "odometry");
  const OdometryBias bias = DrawOdometryBias(c.odometry, rng);
  const auto odom = IntegrateOdometry(truth, c.odometry, bias, rng);
  EXPECT_TRUE(slam::ApproxEqual(odom.front(), slam::Pose2::Identity(), 0.0, 0.0));
  const slam::Pose2 exact = truth.front().Between(truth.back());
  EXPECT_GT((odom.back().translation() - exact.translation()).norm(), 0.01);
}

TEST(OdometryNoiseTest, WheelbaseErrorScalesRotations) {
  std::vector<slam::Pose2> spin;
  for (int i = 0; i <= 90; ++i) spin.emplace_back(2.0, 1.0, i * M_PI / 180.0);
  OdometryBias bias;
  bias.wheelbase_rel = 0.02;
  Rng rng = MakeStream(1, "odometry");
  const auto odom = IntegrateOdometry(spin, OdometryNoiseParams::NoiseFree(), bias, rng);
  EXPECT_NEAR(odom.back().theta_rad, 0.5 * M_PI * 1.02, 1e-9);
  EXPECT_NEAR(odom.back().translation().norm(), 0.0, 1e-12);
}

TEST(OdometryNoiseTest, LargerLeftWheelMakesOdometryCurveLeft) {
  OdometryBias bias;
  bias.left_radius_rel = 0.005;  // left wheel really travels more than the software thinks
  Rng rng = MakeStream(1, "odometry");
  const auto odom = IntegrateOdometry(Straight(10.0), OdometryNoiseParams::NoiseFree(), bias, rng);
  // Measured left travel is short by 1/(1.005): odometry turns left by about 10 m * 0.005 / b.
  const double b = OdometryNoiseParams().wheelbase_m;
  EXPECT_NEAR(odom.back().theta_rad, 10.0 * (1.0 - 1.0 / 1.005) / b, 1e-3);
  EXPECT_GT(odom.back().y_m, 0.0);
}

TEST(OdometryNoiseTest, SlipNoiseGrowsHeadingVarianceWithDistance) {
  OdometryNoiseParams params = OdometryNoiseParams::NoiseFree();
  params.wheel_slip_stddev_sqrt_m = 0.01;
  const auto truth = Straight(10.0);
  const int trials = 300;
  double sum2 = 0.0;
  for (int i = 0; i < trials; ++i) {
    Rng rng = MakeStream(static_cast<uint64_t>(i), "odometry");
    const auto odom = IntegrateOdometry(truth, params, OdometryBias(), rng);
    sum2 += odom.back().theta_rad * odom.back().theta_rad;
  }
  // Var(theta) = 2 k^2 L / b^2.
  const double b = params.wheelbase_m;
  const double expected = 2.0 * 0.01 * 0.01 * 10.0 / (b * b);
  EXPECT_NEAR(sum2 / trials, expected, 0.25 * expected);
}

}  // namespace
}  // namespace tagfleet::sim
