#include "slam/graph/initialization.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

using testing::NoiseModel;

constexpr InitMethod kComposing[] = {InitMethod::kOdometry, InitMethod::kSpanningTree,
                                     InitMethod::kOrientationFirst};

// Two robots on grid walks with loop closures; robot 1 starts elsewhere and, if `link`, is tied
// to robot 0 by one cross-robot edge. Nodes start at dead reckoning in each robot's own frame.
PoseGraph TwoRobotGraph(std::mt19937& rng, const NoiseModel& noise, bool link, size_t n = 150) {
  PoseGraph g;
  const auto truth0 = testing::GridWalk(rng, n, Pose2());
  const auto truth1 = testing::GridWalk(rng, n, Pose2(2, 3, 1.0));
  testing::AddRobotWithOdometry(g, rng, 0, truth0, noise);
  testing::AddRobotWithOdometry(g, rng, 1, truth1, noise);
  testing::AddSameRobotLoopClosures(g, rng, 0, truth0, noise);
  testing::AddSameRobotLoopClosures(g, rng, 1, truth1, noise);
  if (link) {
    const Pose2 z = testing::Perturb(rng, truth0[n / 2].Between(truth1[n / 3]), noise.loop_sigma_m,
                                     noise.loop_sigma_rad);
    if (!g.AddEdge(EdgeKind::kLoopClosure, {0, static_cast<uint32_t>(n / 2)},
                   {1, static_cast<uint32_t>(n / 3)}, z,
                   testing::DiagonalInformation(noise.loop_sigma_m, noise.loop_sigma_rad))
             .ok()) {
      std::abort();
    }
  }
  return g;
}

TEST(InitializationTest, NamesRoundTrip) {
  for (const InitMethod m : {InitMethod::kAsGiven, InitMethod::kOdometry, InitMethod::kSpanningTree,
                             InitMethod::kOrientationFirst}) {
    EXPECT_EQ(ParseInitMethod(InitMethodName(m)), m);
  }
  EXPECT_FALSE(ParseInitMethod("file").has_value());
}

TEST(InitializationTest, NoiseFreeGraphsAreRecoveredExactlyByEveryComposingMethod) {
  NoiseModel exact;
  exact.noise_free = true;
  std::mt19937 rng(41);
  for (int trial = 0; trial < 10; ++trial) {
    PoseGraph base;
    const auto truth0 = testing::GridWalk(rng, 120, Pose2());
    const auto truth1 = testing::GridWalk(rng, 120, Pose2(-4, 1, -2.0));
    testing::AddRobotWithOdometry(base, rng, 0, truth0, exact);
    testing::AddRobotWithOdometry(base, rng, 1, truth1, exact);
    const Eigen::Matrix3d info = testing::DiagonalInformation(0.1, 0.02);
    for (uint32_t k = 10; k < 120; k += 10) {
      ASSERT_TRUE(base.AddEdge(EdgeKind::kLoopClosure, {0, k - 10}, {0, k},
                               truth0[k - 10].Between(truth0[k]), info)
                      .ok());
    }
    ASSERT_TRUE(
        base.AddEdge(EdgeKind::kLoopClosure, {0, 60}, {1, 30}, truth0[60].Between(truth1[30]), info)
            .ok());
    for (const InitMethod m : kComposing) {
      PoseGraph g = base;
      // Scramble everything but the anchor.
      std::uniform_real_distribution<double> u(-5, 5);
      for (size_t i = 1; i < g.num_nodes(); ++i) g.SetEstimate(i, Pose2(u(rng), u(rng), u(rng)));
      if (m == InitMethod::kOdometry) {
        // Robot 1's first pose has no predecessor and keeps its estimate.
        g.SetEstimate(*g.FindNode({1, 0}), base.node(*base.FindNode({1, 0})).estimate);
      }
      ASSERT_TRUE(Initialize(g, m).ok());
      EXPECT_LT(TotalChi2(g), 1e-12) << InitMethodName(m) << " trial " << trial;
      EXPECT_TRUE(ApproxEqual(g.node(0).estimate, base.node(0).estimate));
      EXPECT_LT(testing::MaxRelativeError(g, {truth0, truth1}, 1, 0), 1e-9);
    }
  }
}

TEST(InitializationTest, OrientationFirstDependsOnlyOnAnchorsAndMeasurements) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 10; ++trial) {
    PoseGraph a = TwoRobotGraph(rng, NoiseModel{}, trial % 2 == 0);
    PoseGraph b = a;
    std::uniform_real_distribution<double> u(-50, 50);
    for (size_t i = 0; i < b.num_nodes(); ++i) {
      if (b.AnchorOf(i) != i) b.SetEstimate(i, Pose2(u(rng), u(rng), u(rng)));
    }
    ASSERT_TRUE(InitializeOrientationFirst(a).ok());
    ASSERT_TRUE(InitializeOrientationFirst(b).ok());
    for (size_t i = 0; i < a.num_nodes(); ++i) {
      EXPECT_TRUE(ApproxEqual(a.node(i).estimate, b.node(i).estimate, 1e-7, 1e-9));
    }
  }
}

TEST(InitializationTest, OrientationFirstStartsCloserToTheOptimumThanComposition) {
  std::mt19937 rng(43);
  NoiseModel noisy;
  noisy.odometry_sigma_rad = 0.03;
  for (int trial = 0; trial < 10; ++trial) {
    const PoseGraph base = TwoRobotGraph(rng, noisy, true, 300);
    double chi2[3];
    for (int k = 0; k < 3; ++k) {
      PoseGraph g = base;
      ASSERT_TRUE(Initialize(g, kComposing[k]).ok());
      chi2[k] = TotalChi2(g);
    }
    EXPECT_LT(chi2[2], chi2[0]) << "trial " << trial;
    EXPECT_LT(chi2[2], chi2[1]) << "trial " << trial;
  }
}

TEST(InitializationTest, UnlinkedRobotsStayInTheirOwnFrames) {
  std::mt19937 rng(44);
  const PoseGraph base = TwoRobotGraph(rng, NoiseModel{}, false);
  ASSERT_EQ(base.Anchors().size(), 2u);
  for (const InitMethod m : kComposing) {
    PoseGraph g = base;
    ASSERT_TRUE(Initialize(g, m).ok());
    for (const size_t anchor : g.Anchors()) {
      EXPECT_TRUE(ApproxEqual(g.node(anchor).estimate, base.node(anchor).estimate));
    }
    for (const GraphNode& n : g.nodes()) {
      EXPECT_TRUE(std::isfinite(n.estimate.x_m) && std::isfinite(n.estimate.theta_rad));
    }
  }
}

TEST(InitializationTest, PriorsGiveTheFrameOfTheirComponent) {
  PoseGraph g;
  for (uint32_t i = 0; i < 4; ++i) ASSERT_TRUE(g.AddNode({0, i}, Pose2()).ok());
  const Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  for (uint32_t i = 1; i < 4; ++i) {
    ASSERT_TRUE(
        g.AddEdge(EdgeKind::kOdometry, {0, i - 1}, {0, i}, Pose2(1, 0, M_PI / 2), info).ok());
  }
  ASSERT_TRUE(g.AddPrior({0, 2}, Pose2(5, 5, 3.0), info).ok());
  for (const InitMethod m : {InitMethod::kSpanningTree, InitMethod::kOrientationFirst}) {
    PoseGraph h = g;
    for (size_t i = 0; i < h.num_nodes(); ++i) h.SetEstimate(i, Pose2(9, -9, 1));
    ASSERT_TRUE(Initialize(h, m).ok());
    EXPECT_LT(TotalChi2(h), 1e-18) << InitMethodName(m);
    EXPECT_TRUE(ApproxEqual(h.node(2).estimate, Pose2(5, 5, 3.0), 1e-9, 1e-9));
  }
}

TEST(InitializationTest, OdometryKeepsPosesAfterAGapAndPrefersOdometryEdges) {
  PoseGraph g(PoseGraph::Options{.align_components_on_merge = false});
  const Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  for (const uint32_t i : {0u, 1u, 2u, 5u, 6u}) ASSERT_TRUE(g.AddNode({0, i}, Pose2(i, 7, 0)).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kLoopClosure, {0, 0}, {0, 1}, Pose2(0, 1, 0), info).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 1}, {0, 0}, Pose2(-1, 0, 0), info).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 1}, {0, 2}, Pose2(1, 0, 0), info).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kLoopClosure, {0, 0}, {0, 5}, Pose2(3, 3, 0), info).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 5}, {0, 6}, Pose2(0, 2, 0), info).ok());
  InitializeByOdometry(g);
  EXPECT_TRUE(ApproxEqual(g.node(1).estimate, Pose2(1, 7, 0)));  // Reverse odometry edge.
  EXPECT_TRUE(ApproxEqual(g.node(2).estimate, Pose2(2, 7, 0)));
  EXPECT_TRUE(ApproxEqual(g.node(3).estimate, Pose2(5, 7, 0)));  // After the gap: unchanged.
  EXPECT_TRUE(ApproxEqual(g.node(4).estimate, Pose2(5, 9, 0)));
}

}  // namespace
}  // namespace tagfleet::slam
