#include "sim/trajectory_generator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/path_planner.h"
#include "sim/scenarios.h"

namespace tagfleet::sim {
namespace {

TimedTrajectory SupermarketTrajectory(uint64_t seed, double length_m, ScenarioConfig* config) {
  *config = *ScenarioByName("supermarket");
  Rng rng = MakeStream(seed, "test");
  LoopRouteSpec spec = config->loops;
  spec.length_m = length_m;
  const Route route = PlanLoopRoute(config->layout.graph, 0, spec, rng);
  return GenerateTrajectory(route, config->motion, rng);
}

TEST(TrajectoryGeneratorTest, SpeedsAndTurnRatesStayWithinLimits) {
  ScenarioConfig c;
  const TimedTrajectory t = SupermarketTrajectory(1, 120.0, &c);
  const double dt = c.motion.sample_period_s;
  ASSERT_GT(t.poses.size(), 100u);
  for (size_t k = 1; k < t.poses.size(); ++k) {
    EXPECT_NEAR(t.stamps_s[k] - t.stamps_s[k - 1], dt, 1e-9);
    const double v = (t.poses[k].translation() - t.poses[k - 1].translation()).norm() / dt;
    // Sideways wander adds a little to the speed along the centre line.
    ASSERT_LE(v, c.motion.max_speed_mps * 1.02) << k;
    const double w =
        std::abs(slam::WrapAngle(t.poses[k].theta_rad - t.poses[k - 1].theta_rad)) / dt;
    // Turning on the spot at most rotate_speed; in a fillet v * curvature <= sqrt(a_lat / r),
    // which is lower here; wander adds a little.
    ASSERT_LE(w, c.motion.rotate_speed_radps * 1.1) << k;
  }
  const double moving_speed = t.length_m / t.moving_time_s;
  EXPECT_GT(moving_speed, 0.25);
  EXPECT_LT(moving_speed, c.motion.max_speed_mps);
}

TEST(TrajectoryGeneratorTest, LengthMatchesTheRouteAndPathStaysInTheAisles) {
  ScenarioConfig c;
  const TimedTrajectory t = SupermarketTrajectory(2, 200.0, &c);
  EXPECT_NEAR(t.length_m, 200.0, 200.0 * 0.02);
  for (const auto& pose : t.poses) {
    ASSERT_FALSE(c.layout.InsideObstacle(pose.translation())) << pose.x_m << " " << pose.y_m;
  }
}

TEST(TrajectoryGeneratorTest, TurnsOnTheSpotWhereTheRouteReverses) {
  MotionSpec spec;
  spec.wander.amplitude_m = 0.0;
  const Route route = BuildRoute({{{0, 0}}, {{4, 0}}, {{1, 0}}}, 0.5, 100.0);
  Rng rng = MakeStream(1, "test");
  const TimedTrajectory t = GenerateTrajectory(route, spec, rng);
  EXPECT_NEAR(t.length_m, 7.0, 1e-6);
  EXPECT_NEAR(std::abs(slam::WrapAngle(t.poses.back().theta_rad)), M_PI, 1e-9);
  EXPECT_NEAR(t.poses.back().x_m, 1.0, 1e-9);
  // Standing before, turning, standing after: less moving time than duration.
  EXPECT_LT(t.moving_time_s, t.duration_s - spec.start_wait_s);
}

TEST(TrajectoryGeneratorTest, StopsHoldThePose) {
  MotionSpec spec;
  spec.start_wait_s = 0.0;
  spec.end_wait_s = 0.0;
  const Route route = BuildRoute({{{0, 0}}, {{3, 0}, 5.0}, {{6, 0}}}, 0.5, 100.0);
  Rng rng = MakeStream(1, "test");
  const TimedTrajectory t = GenerateTrajectory(route, spec, rng);
  int still = 0;
  for (size_t k = 1; k < t.poses.size(); ++k) {
    if ((t.poses[k].translation() - t.poses[k - 1].translation()).norm() < 1e-9) ++still;
  }
  EXPECT_GE(still * spec.sample_period_s, 4.8);
}

}  // namespace
}  // namespace tagfleet::sim
