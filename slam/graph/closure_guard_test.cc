#include "slam/graph/closure_guard.h"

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

// Two laps of a 10 m square, 0.5 m steps, drifting odometry (heading bias); lap 2 retraces
// lap 1, so node i of lap 1 and node i of lap 2 are the same place with the same heading.
struct Loop {
  static constexpr int kPerLap = 80;
  std::vector<Pose2> truth;
  PoseGraph graph;

  Loop() {
    for (int i = 0; i < 2 * kPerLap; ++i) {
      const double s = 0.5 * (i % kPerLap);
      const int side = static_cast<int>(s / 10.0);
      const double u = s - 10.0 * side;
      const Pose2 corners[] = {Pose2(u, 0, 0), Pose2(10, u, M_PI / 2), Pose2(10 - u, 10, M_PI),
                               Pose2(0, 10 - u, -M_PI / 2)};
      truth.push_back(corners[side]);
    }
    std::mt19937 rng(11);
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

TEST(ClosureGuardTest, KeepsEveryConsistentClosure) {
  Loop loop;
  for (uint32_t i = 0; i < Loop::kPerLap; i += 4)
    ASSERT_TRUE(loop.Close(i, i + Loop::kPerLap).ok());
  auto r = SolveWithClosureGuard(loop.graph, Robust());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->dropped.empty());
  EXPECT_EQ(r->rounds, 1);
  EXPECT_LT(loop.MeanError(r->solve.estimates), 0.5 * loop.MeanError(loop.graph.Estimates()));
}

TEST(ClosureGuardTest, DropsFlippedAndMisplacedClosuresIncludingAnAgreeingGroup) {
  Loop loop;
  for (uint32_t i = 0; i < Loop::kPerLap; i += 4)
    ASSERT_TRUE(loop.Close(i, i + Loop::kPerLap).ok());
  Loop clean = loop;
  const size_t first_wrong = loop.graph.num_edges();
  // Same place, heading wrong by pi (an opposite pass taken for a same-direction revisit).
  ASSERT_TRUE(loop.Close(10, 10 + Loop::kPerLap, Pose2(0, 0, M_PI)).ok());
  ASSERT_TRUE(loop.Close(50, 50 + Loop::kPerLap, Pose2(0, 0, M_PI)).ok());
  // A group of closures that agree with each other: lap 2's side 2 (nodes 40..59) matched to
  // lap 1's side 0 (a look-alike aisle 10 m away).
  for (uint32_t k = 41; k < 59; k += 3) ASSERT_TRUE(loop.Close(k - 40, k + Loop::kPerLap).ok());
  const size_t wrong = loop.graph.num_edges() - first_wrong;

  auto plain = Solve(loop.graph, Robust());
  auto guarded = SolveWithClosureGuard(loop.graph, Robust());
  auto reference = Solve(clean.graph, Robust());
  ASSERT_TRUE(plain.ok() && guarded.ok() && reference.ok());
  std::vector<size_t> dropped = guarded->dropped;
  std::sort(dropped.begin(), dropped.end());
  ASSERT_EQ(dropped.size(), wrong);
  for (size_t k = 0; k < wrong; ++k) EXPECT_EQ(dropped[k], first_wrong + k);
  for (double c : guarded->dropped_chi2) EXPECT_GT(c, ClosureGuardOptions{}.chi2_bound);
  const double clean_error = loop.MeanError(reference->estimates);
  EXPECT_LE(loop.MeanError(guarded->solve.estimates), clean_error + 0.02);
  EXPECT_GT(loop.MeanError(plain->estimates), loop.MeanError(guarded->solve.estimates));
}

TEST(ClosureGuardTest, GraphWithoutEdgesKeepsNodesAndTheOtherEdges) {
  Loop loop;
  ASSERT_TRUE(loop.Close(0, Loop::kPerLap).ok());
  std::vector<bool> drop(loop.graph.num_edges(), false);
  drop.back() = true;
  auto g = GraphWithoutEdges(loop.graph, loop.graph.Estimates(), drop);
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->num_nodes(), loop.graph.num_nodes());
  EXPECT_EQ(g->num_edges(), loop.graph.num_edges() - 1);
  EXPECT_EQ(g->NumEdgesOfKind(EdgeKind::kLoopClosure), 0u);
  EXPECT_FALSE(GraphWithoutEdges(loop.graph, loop.graph.Estimates(), {}).ok());
  EXPECT_FALSE(ClosureGuardOptions{.chi2_bound = 0.0}.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::slam
