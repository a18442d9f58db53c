#include "slam/graph/optimizer.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/graph/graph_test_util.h"
#include "slam/graph/initialization.h"

namespace tagfleet::slam {
namespace {

using testing::NoiseModel;

struct Fleet {
  PoseGraph graph;
  std::vector<std::vector<Pose2>> truth;
};

// Robots on grid walks, each with its own loop closures, nodes at dead reckoning in each robot's
// own frame; robot r starts at a different place and heading.
Fleet MakeFleet(std::mt19937& rng, uint32_t robots, size_t poses, const NoiseModel& noise = {}) {
  Fleet f;
  for (uint32_t r = 0; r < robots; ++r) {
    f.truth.push_back(testing::GridWalk(rng, poses, Pose2(3.0 * r, -2.0 * r, 0.9 * r)));
    testing::AddRobotWithOdometry(f.graph, rng, r, f.truth[r], noise);
    testing::AddSameRobotLoopClosures(f.graph, rng, r, f.truth[r], noise);
  }
  return f;
}

Status Link(Fleet& f, std::mt19937& rng, NodeKey a, NodeKey b, const NoiseModel& noise = {}) {
  const Pose2 z =
      testing::Perturb(rng, f.truth[a.robot][a.index].Between(f.truth[b.robot][b.index]),
                       noise.loop_sigma_m, noise.loop_sigma_rad);
  return f.graph.AddEdge(EdgeKind::kLoopClosure, a, b, z,
                         testing::DiagonalInformation(noise.loop_sigma_m, noise.loop_sigma_rad));
}

bool AllFinite(const PoseGraph& g) {
  for (const GraphNode& n : g.nodes()) {
    if (!std::isfinite(n.estimate.x_m) || !std::isfinite(n.estimate.y_m) ||
        !std::isfinite(n.estimate.theta_rad)) {
      return false;
    }
  }
  return true;
}

double MaxDisplacement(const std::vector<Pose2>& a, const std::vector<Pose2>& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, (a[i].translation() - b[i].translation()).norm());
  }
  return worst;
}

TEST(OptimizerTest, TwoRobotsLinkedBySingleCrossRobotEdgeComeOutInOneFrame) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 5; ++trial) {
    Fleet f = MakeFleet(rng, 2, 200);
    ASSERT_EQ(f.graph.NumComponents(), 2u);
    // Before the link, robot 1 sits in its own frame: far off in robot 0's.
    const double separate_error_m = testing::MaxRelativeError(f.graph, f.truth, 1, 0);
    ASSERT_TRUE(Link(f, rng, {0, 100}, {1, 50}).ok());
    EXPECT_EQ(f.graph.NumComponents(), 1u);
    ASSERT_EQ(f.graph.Anchors(), std::vector<size_t>{*f.graph.FindNode({0, 0})});
    const Pose2 anchor = f.graph.node(0).estimate;

    ASSERT_TRUE(Initialize(f.graph, InitMethod::kOrientationFirst).ok());
    const StatusOr<OptimizerSummary> s = Optimize(f.graph, OptimizerOptions{});
    ASSERT_TRUE(s.ok());
    EXPECT_TRUE(s->usable);
    EXPECT_LT(s->final_chi2, s->initial_chi2 + 1e-9);
    EXPECT_TRUE(ApproxEqual(f.graph.node(0).estimate, anchor, 0.0, 0.0));
    const double joint_error_m = testing::MaxRelativeError(f.graph, f.truth, 1, 0);
    EXPECT_LT(joint_error_m, 1.0) << "trial " << trial;
    EXPECT_GT(separate_error_m, 3.0) << "trial " << trial;
    EXPECT_LT(testing::MaxRelativeError(f.graph, f.truth, 0, 0), 1.0);
  }
}

TEST(OptimizerTest, TwoUnlinkedRobotsKeepTwoAnchorsAndStayFinite) {
  std::mt19937 rng(52);
  for (int trial = 0; trial < 5; ++trial) {
    Fleet f = MakeFleet(rng, 2, 200);
    const std::vector<size_t> anchors = f.graph.Anchors();
    ASSERT_EQ(anchors.size(), 2u);
    const std::vector<Pose2> before = f.graph.Estimates();
    for (const InitMethod m :
         {InitMethod::kAsGiven, InitMethod::kSpanningTree, InitMethod::kOrientationFirst}) {
      PoseGraph g = f.graph;
      ASSERT_TRUE(Initialize(g, m).ok());
      const StatusOr<OptimizerSummary> s = Optimize(g, OptimizerOptions{});
      ASSERT_TRUE(s.ok());
      EXPECT_TRUE(s->usable);
      EXPECT_TRUE(AllFinite(g));
      EXPECT_EQ(g.Anchors(), anchors);
      for (const size_t a : anchors) {
        EXPECT_TRUE(ApproxEqual(g.node(a).estimate, before[a], 0.0, 0.0));
      }
      // Each robot is right relative to its own first pose.
      EXPECT_LT(testing::MaxRelativeError(g, f.truth, 0, 0), 1.0);
      EXPECT_LT(testing::MaxRelativeError(g, f.truth, 1, 1), 1.0);
    }
  }
}

TEST(OptimizerTest, RobustLossLimitsThePullOfAGrossOutlierLoopClosure) {
  std::mt19937 rng(53);
  NoiseModel noise;
  Fleet f = MakeFleet(rng, 1, 300, noise);
  ASSERT_TRUE(Initialize(f.graph, InitMethod::kOrientationFirst).ok());
  ASSERT_TRUE(Optimize(f.graph, OptimizerOptions{})->usable);
  const std::vector<Pose2> clean = f.graph.Estimates();

  // A wrong zero-displacement closure between poses several metres apart (a false RFID match).
  uint32_t far = 0;
  for (uint32_t k = 0; k < f.truth[0].size(); ++k) {
    if ((f.truth[0][k].translation() - f.truth[0][150].translation()).norm() > 6.0) far = k;
  }
  ASSERT_GT(far, 0u);
  ASSERT_TRUE(f.graph
                  .AddEdge(EdgeKind::kLoopClosure, {0, 150}, {0, far}, Pose2(),
                           testing::DiagonalInformation(noise.loop_sigma_m, noise.loop_sigma_rad))
                  .ok());

  OptimizerOptions plain;
  PoseGraph g_plain = f.graph;
  ASSERT_TRUE(Optimize(g_plain, plain)->usable);
  const double pull_plain_m = MaxDisplacement(g_plain.Estimates(), clean);

  for (const LossKind kind : {LossKind::kCauchy, LossKind::kHuber}) {
    OptimizerOptions robust;
    robust.loop_closure_loss = {kind, 1.0};
    PoseGraph g_robust = f.graph;
    const StatusOr<OptimizerSummary> s = Optimize(g_robust, robust);
    ASSERT_TRUE(s.ok() && s->usable);
    const double pull_robust_m = MaxDisplacement(g_robust.Estimates(), clean);
    ::testing::Test::RecordProperty(std::string("pull_m_") + LossKindName(kind),
                                    std::to_string(pull_robust_m));
    EXPECT_GT(pull_plain_m, 1.0);
    EXPECT_LT(pull_robust_m, 0.1 * pull_plain_m)
        << LossKindName(kind) << ": " << pull_robust_m << " m vs " << pull_plain_m << " m";
    // The robust cost discounts the outlier, the plain χ² does not.
    EXPECT_LT(s->final_robust_cost, s->final_chi2);
  }
  ::testing::Test::RecordProperty("pull_m_none", std::to_string(pull_plain_m));
}

TEST(OptimizerTest, WithoutRobustLossTheRobustCostIsTheChi2) {
  std::mt19937 rng(54);
  Fleet f = MakeFleet(rng, 1, 100);
  const StatusOr<OptimizerSummary> s = Optimize(f.graph, OptimizerOptions{});
  ASSERT_TRUE(s.ok() && s->usable);
  EXPECT_NEAR(s->initial_robust_cost, s->initial_chi2, 1e-9 * s->initial_chi2);
  EXPECT_NEAR(s->final_robust_cost, s->final_chi2, 1e-9 * s->initial_chi2);
  EXPECT_NEAR(s->final_chi2, TotalChi2(f.graph), 1e-12 * s->initial_chi2);
  EXPECT_LT(s->final_chi2, s->initial_chi2);
}

TEST(OptimizerTest, WarmStartFromTheOptimumNeedsAlmostNoWork) {
  std::mt19937 rng(55);
  Fleet f = MakeFleet(rng, 3, 150);
  ASSERT_TRUE(Link(f, rng, {0, 10}, {1, 20}).ok());
  ASSERT_TRUE(Link(f, rng, {2, 30}, {1, 40}).ok());
  const StatusOr<OptimizerSummary> first = Optimize(f.graph, OptimizerOptions{});
  ASSERT_TRUE(first.ok() && first->usable);
  const StatusOr<OptimizerSummary> second = Optimize(f.graph, OptimizerOptions{});
  ASSERT_TRUE(second.ok() && second->usable);
  EXPECT_LE(second->iterations, 2);
  EXPECT_NEAR(second->initial_chi2, first->final_chi2, 1e-9 * first->final_chi2);
  EXPECT_LE(second->final_chi2, first->final_chi2 * (1 + 1e-9));
}

TEST(OptimizerTest, IterationAndTimeBudgetsAreRespected) {
  std::mt19937 rng(56);
  Fleet f = MakeFleet(rng, 1, 200);
  OptimizerOptions one;
  one.max_iterations = 1;
  one.initial_trust_region_radius = 1e4;
  PoseGraph g = f.graph;
  const StatusOr<OptimizerSummary> s = Optimize(g, one);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->usable);
  EXPECT_LE(s->iterations, 1);
  EXPECT_FALSE(s->converged);

  OptimizerOptions quick;
  quick.max_seconds = 1e-9;
  int progress_calls = 0;
  quick.progress = [&progress_calls](const OptimizerProgress&) { ++progress_calls; };
  const StatusOr<OptimizerSummary> t = Optimize(f.graph, quick);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->usable);
  EXPECT_LE(t->iterations, 1);
  EXPECT_GE(progress_calls, 1);
}

TEST(OptimizerTest, SolveLeavesTheGraphAloneAndOptimizeWritesBack) {
  std::mt19937 rng(57);
  Fleet f = MakeFleet(rng, 1, 100);
  const std::vector<Pose2> before = f.graph.Estimates();
  const StatusOr<SolveResult> r = Solve(f.graph, OptimizerOptions{});
  ASSERT_TRUE(r.ok() && r->summary.usable);
  EXPECT_EQ(MaxDisplacement(f.graph.Estimates(), before), 0.0);
  EXPECT_GT(MaxDisplacement(r->estimates, before), 0.0);
  ASSERT_TRUE(Optimize(f.graph, OptimizerOptions{}).ok());
  EXPECT_LT(MaxDisplacement(f.graph.Estimates(), r->estimates), 1e-12);
}

TEST(OptimizerTest, InvalidOptionsAreRejectedWithoutTouchingTheGraph) {
  std::mt19937 rng(58);
  Fleet f = MakeFleet(rng, 1, 30);
  const std::vector<Pose2> before = f.graph.Estimates();
  OptimizerOptions bad;
  bad.loop_closure_loss = {LossKind::kCauchy, -1.0};
  EXPECT_EQ(Optimize(f.graph, bad).status().code(), StatusCode::kInvalidArgument);
  bad = OptimizerOptions{};
  bad.max_seconds = 0.0;
  EXPECT_FALSE(Optimize(f.graph, bad).ok());
  bad = OptimizerOptions{};
  bad.num_threads = 0;
  EXPECT_FALSE(Optimize(f.graph, bad).ok());
  EXPECT_EQ(MaxDisplacement(f.graph.Estimates(), before), 0.0);
}

TEST(OptimizerTest, PriorsFixTheGaugeInsteadOfAnAnchor) {
  PoseGraph g;
  for (uint32_t i = 0; i < 3; ++i) ASSERT_TRUE(g.AddNode({0, i}, Pose2()).ok());
  const Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(1, 0, 0.5), info).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 1}, {0, 2}, Pose2(1, 0, 0.5), info).ok());
  ASSERT_TRUE(g.AddPrior({0, 0}, Pose2(2, 3, -1.0), info).ok());
  ASSERT_TRUE(
      g.AddPrior({0, 2}, Pose2(2, 3, -1.0) * Pose2(1, 0, 0.5) * Pose2(1, 0, 0.5), info).ok());
  for (size_t i = 0; i < 3; ++i) g.SetEstimate(i, Pose2(-4, 4, 2));
  EXPECT_TRUE(g.Anchors().empty());
  const StatusOr<OptimizerSummary> s = Optimize(g, OptimizerOptions{});
  ASSERT_TRUE(s.ok() && s->usable);
  EXPECT_LT(s->final_chi2, 1e-12);
  EXPECT_TRUE(ApproxEqual(g.node(0).estimate, Pose2(2, 3, -1.0), 1e-6, 1e-6));
}

TEST(OptimizerTest, GraphWithoutEdgesIsANoOp) {
  PoseGraph g;
  ASSERT_TRUE(g.AddNode({4, 0}, Pose2(1, 2, 3)).ok());
  const StatusOr<OptimizerSummary> s = Optimize(g, OptimizerOptions{});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->usable);
  EXPECT_EQ(s->iterations, 0);
  EXPECT_TRUE(ApproxEqual(g.node(0).estimate, Pose2(1, 2, 3), 0.0, 0.0));
}

}  // namespace
}  // namespace tagfleet::slam
