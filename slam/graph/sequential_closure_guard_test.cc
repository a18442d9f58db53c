#include "slam/graph/sequential_closure_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tagfleet::slam {
namespace {

Eigen::Matrix3d Information(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1 / (sigma_m * sigma_m), 1 / (sigma_m * sigma_m),
                         1 / (sigma_rad * sigma_rad))
      .asDiagonal();
}

// Three laps of a 10 m square, 0.5 m steps, drifting odometry; node i of every lap is the same
// place with the same heading.
struct Laps {
  static constexpr int kPerLap = 80;
  std::vector<Pose2> truth;
  PoseGraph graph;

  Laps() {
    for (int i = 0; i < 3 * kPerLap; ++i) {
      const double s = 0.5 * (i % kPerLap);
      const int side = static_cast<int>(s / 10.0);
      const double u = s - 10.0 * side;
      const Pose2 corners[] = {Pose2(u, 0, 0), Pose2(10, u, M_PI / 2), Pose2(10 - u, 10, M_PI),
                               Pose2(0, 10 - u, -M_PI / 2)};
      truth.push_back(corners[side]);
    }
    std::mt19937 rng(9);
    std::normal_distribution<double> n(0.0, 1.0);
    Pose2 odo = truth.front();
    EXPECT_TRUE(graph.AddNode({0, 0}, odo).ok());
    for (size_t i = 1; i < truth.size(); ++i) {
      Pose2 inc = truth[i - 1].Between(truth[i]);
      inc.theta_rad += 0.002 + 0.001 * n(rng);
      inc.x_m += 0.005 * n(rng);
      odo = odo * inc;
      EXPECT_TRUE(graph.AddNode({0, static_cast<uint32_t>(i)}, odo).ok());
      EXPECT_TRUE(graph
                      .AddEdge(EdgeKind::kOdometry, {0, static_cast<uint32_t>(i - 1)},
                               {0, static_cast<uint32_t>(i)}, inc, Information(0.02, 0.01))
                      .ok());
    }
  }
  Status Close(uint32_t a, uint32_t b, const Pose2& z = Pose2::Identity()) {
    return graph.AddEdge(EdgeKind::kLoopClosure, {0, a}, {0, b}, z, Information(0.3, 0.1));
  }
  double MeanError(const std::vector<Pose2>& est) const {
    double sum = 0;
    for (size_t i = 0; i < est.size(); ++i)
      sum += std::hypot(est[i].x_m - truth[i].x_m, est[i].y_m - truth[i].y_m);
    return sum / static_cast<double>(est.size());
  }
};

OptimizerOptions Robust() {
  OptimizerOptions o;
  o.loop_closure_loss = {LossKind::kCauchy, 1.0};
  return o;
}

TEST(SequentialClosureGuardTest, KeepsEveryConsistentClosure) {
  Laps laps;
  for (uint32_t i = 0; i < Laps::kPerLap; i += 4) {
    ASSERT_TRUE(laps.Close(i, i + Laps::kPerLap).ok());
    ASSERT_TRUE(laps.Close(i + 2, i + 2 + 2 * Laps::kPerLap).ok());
  }
  auto r = SolveWithSequentialClosureGuard(laps.graph, Robust());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->dropped.empty());
  EXPECT_GE(r->rounds, SequentialGuardOptions{}.batches);
  EXPECT_LT(laps.MeanError(r->solve.estimates), 0.5 * laps.MeanError(laps.graph.Estimates()));
}

TEST(SequentialClosureGuardTest, DropsWrongClosuresInArrivalOrder) {
  Laps laps;
  for (uint32_t i = 0; i < Laps::kPerLap; i += 4) {
    ASSERT_TRUE(laps.Close(i, i + Laps::kPerLap).ok());
    ASSERT_TRUE(laps.Close(i + 2, i + 2 + 2 * Laps::kPerLap).ok());
  }
  Laps clean = laps;
  const size_t first_wrong = laps.graph.num_edges();
  for (uint32_t i : {6u, 46u})
    ASSERT_TRUE(laps.Close(i, i + Laps::kPerLap, Pose2(0, 0, M_PI)).ok());
  for (uint32_t k = 41; k < 59; k += 3) ASSERT_TRUE(laps.Close(k - 40, k + Laps::kPerLap).ok());
  const size_t wrong = laps.graph.num_edges() - first_wrong;
  // Node stamps: 0.5 s per node; the order is the same as the index here.
  std::vector<double> stamps(laps.graph.num_nodes());
  for (size_t n = 0; n < stamps.size(); ++n) stamps[n] = 0.5 * static_cast<double>(n);

  auto r = SolveWithSequentialClosureGuard(laps.graph, Robust(), stamps);
  auto reference = Solve(clean.graph, Robust());
  ASSERT_TRUE(r.ok() && reference.ok());
  std::vector<size_t> dropped = r->dropped;
  std::sort(dropped.begin(), dropped.end());
  ASSERT_EQ(dropped.size(), wrong);
  for (size_t k = 0; k < wrong; ++k) EXPECT_EQ(dropped[k], first_wrong + k);
  EXPECT_LE(laps.MeanError(r->solve.estimates), laps.MeanError(reference->estimates) + 0.02);
  EXPECT_FALSE(
      SolveWithSequentialClosureGuard(laps.graph, Robust(), std::span(stamps).first(2)).ok());
  SequentialGuardOptions none;
  none.batches = 0;
  EXPECT_FALSE(none.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::slam
