// Odometry alone against ground truth on supermarket runs: the paper reports a mean residual of
// 1.23 m after aligning odometry to ground truth (Sect. V-B). The odometry error magnitudes in
// scenarios.cc were chosen so that ten seeds average about that; this test keeps them there.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim/simulator.h"
#include "slam/eval/trajectory_evaluation.h"

namespace tagfleet::sim {
namespace {

double OdometryResidualAtInquiries(const io::Dataset& ds, const std::string& robot) {
  std::vector<double> stamps;
  for (const slam::Inquiry* q : ds.InquiriesOf(robot)) stamps.push_back(q->stamp_s);
  const std::vector<slam::RobotTrajectory> estimate = {
      {robot, slam::SampleTrajectory(ds.OdometryOf(robot), stamps)}};
  const std::vector<slam::RobotTrajectory> truth = {{robot, ds.GroundTruthOf(robot)}};
  return slam::EvaluateTrajectories(estimate, truth).robots.at(0).stats.mean_m;
}

TEST(OdometryResidualTest, TenSupermarketRunsAverageAboutThePapersResidual) {
  double sum = 0.0;
  std::string line;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SimulationOptions o;
    o.scenario = "supermarket";
    o.seed = seed;
    StatusOr<SimulationResult> r = Simulate(o);
    ASSERT_TRUE(r.ok());
    const double residual = OdometryResidualAtInquiries(r->dataset, "r1");
    EXPECT_GT(residual, 0.1);
    EXPECT_LT(residual, 3.0);
    sum += residual;
    char buf[32];
    std::snprintf(buf, sizeof(buf), " %.2f", residual);
    line += buf;
  }
  std::printf("odometry mean residuals, seeds 1-10:%s; mean %.3f m\n", line.c_str(), sum / 10.0);
  EXPECT_NEAR(sum / 10.0, 1.2, 0.2);
}

TEST(OdometryResidualTest, NoiseFreeOdometryHasNoResidual) {
  SimulationOptions o;
  o.scenario = "supermarket";
  o.seed = 1;
  o.length_m = 50.0;
  o.noise_free_odometry = true;
  StatusOr<SimulationResult> r = Simulate(o);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(OdometryResidualAtInquiries(r->dataset, "r1"), 1e-6);
}

}  // namespace
}  // namespace tagfleet::sim
