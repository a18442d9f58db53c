#include "slam/graph/pose_graph.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/graph/edge_error.h"
#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

const Eigen::Matrix3d kInfo = Eigen::Matrix3d::Identity();

TEST(PoseGraphTest, RejectsDuplicateNodesAndBadEdges) {
  PoseGraph g;
  ASSERT_TRUE(g.AddNode({0, 0}, Pose2()).ok());
  ASSERT_TRUE(g.AddNode({0, 1}, Pose2(1, 0, 0)).ok());
  const auto dup = g.AddNode({0, 1}, Pose2());
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.status().message().find("pose 1 of robot 0"), std::string::npos);
  EXPECT_FALSE(g.AddNode({0, 2}, Pose2(std::nan(""), 0, 0)).ok());

  const Status missing = g.AddEdge(EdgeKind::kOdometry, {0, 0}, {3, 9}, Pose2(), kInfo);
  EXPECT_EQ(missing.code(), StatusCode::kNotFound);
  EXPECT_NE(missing.message().find("pose 9 of robot 3"), std::string::npos);
  EXPECT_FALSE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 0}, Pose2(), kInfo).ok());
  EXPECT_FALSE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(),
                         Eigen::Vector3d(1, 0, 1).asDiagonal().toDenseMatrix())
                   .ok());
  EXPECT_FALSE(g.AddEdge(EdgeKind::kPrior, {0, 0}, {0, 1}, Pose2(), kInfo).ok());
  EXPECT_FALSE(g.AddPrior({5, 5}, Pose2(), kInfo).ok());
  EXPECT_EQ(g.num_edges(), 0u);
  EXPECT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(1, 0, 0), kInfo).ok());
  EXPECT_EQ(g.num_edges(), 1u);
  EXPECT_EQ(g.EdgesOf(0).size(), 1u);
  EXPECT_EQ(g.EdgesOf(1).size(), 1u);
}

TEST(PoseGraphTest, ComponentsMergeAndKeepSmallestKeyAsAnchor) {
  PoseGraph g;
  for (uint32_t r = 0; r < 3; ++r) {
    for (uint32_t i = 0; i < 4; ++i) ASSERT_TRUE(g.AddNode({r, i}, Pose2(i, r, 0)).ok());
  }
  EXPECT_EQ(g.NumComponents(), 12u);
  for (uint32_t r = 0; r < 3; ++r) {
    for (uint32_t i = 1; i < 4; ++i) {
      ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {r, i - 1}, {r, i}, Pose2(1, 0, 0), kInfo).ok());
    }
  }
  EXPECT_EQ(g.NumComponents(), 3u);
  EXPECT_EQ(g.Anchors().size(), 3u);
  // Link robot 2 to robot 1 from robot 2's side: the anchor is still robot 1's first pose.
  ASSERT_TRUE(g.AddEdge(EdgeKind::kLoopClosure, {2, 3}, {1, 2}, Pose2(), kInfo).ok());
  EXPECT_EQ(g.NumComponents(), 2u);
  const size_t r1 = *g.FindNode({1, 0}), r2 = *g.FindNode({2, 1});
  EXPECT_EQ(g.AnchorOf(r2), r1);
  EXPECT_EQ(g.Anchors(), (std::vector<size_t>{*g.FindNode({0, 0}), r1}));
}

TEST(PoseGraphTest, MergeMovesTheJoiningComponentRigidlyOntoTheNewEdge) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    PoseGraph g;
    testing::NoiseModel noise;
    const auto truth_a = testing::GridWalk(rng, 20, Pose2());
    const auto truth_b = testing::GridWalk(rng, 20, Pose2(3, 1, 2.0));
    testing::AddRobotWithOdometry(g, rng, 1, truth_a, noise);
    testing::AddRobotWithOdometry(g, rng, 0, truth_b, noise);
    const std::vector<Pose2> before = g.Estimates();
    // Robot 0 has the smaller key, so robot 1 is the one that moves.
    const Pose2 z = testing::Perturb(rng, truth_a[7].Between(truth_b[12]), 0.3, 0.3);
    ASSERT_TRUE(g.AddEdge(EdgeKind::kLoopClosure, {1, 7}, {0, 12}, z, kInfo).ok());
    EXPECT_EQ(g.NumComponents(), 1u);
    const size_t from = *g.FindNode({1, 7}), to = *g.FindNode({0, 12});
    EXPECT_LT(RelativePoseError(g.node(from).estimate, g.node(to).estimate, z).norm(), 1e-9);
    for (size_t i = 0; i < g.num_nodes(); ++i) {
      if (g.node(i).key.robot == 0) {
        EXPECT_TRUE(ApproxEqual(g.node(i).estimate, before[i]));
      }
      for (size_t j = 0; j < g.num_nodes(); ++j) {
        if (g.node(i).key.robot != g.node(j).key.robot) continue;
        EXPECT_TRUE(ApproxEqual(g.node(i).estimate.Between(g.node(j).estimate),
                                before[i].Between(before[j]), 1e-8, 1e-9));
      }
    }
  }
}

TEST(PoseGraphTest, AJoiningSingletonMovesAloneOntoTheNewEdge) {
  PoseGraph g;
  for (uint32_t i = 0; i < 3; ++i) ASSERT_TRUE(g.AddNode({0, i}, Pose2(i, 0, 0)).ok());
  ASSERT_TRUE(g.AddNode({1, 0}, Pose2(4, 4, 1)).ok());  // Another singleton, never linked.
  ASSERT_TRUE(g.AddNode({0, 3}, Pose2(9, -9, 2)).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(1, 0, 0), kInfo).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 1}, {0, 2}, Pose2(1, 0, 0), kInfo).ok());
  ASSERT_TRUE(g.AddPrior({0, 0}, Pose2(10, 5, M_PI / 2), kInfo).ok());
  const std::vector<Pose2> before = g.Estimates();
  const Pose2 z(1, 0.5, 0.25);
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 2}, {0, 3}, z, kInfo).ok());
  const size_t joined = *g.FindNode({0, 3});
  EXPECT_TRUE(ApproxEqual(g.node(joined).estimate, g.node(*g.FindNode({0, 2})).estimate * z));
  for (size_t i = 0; i < g.num_nodes(); ++i) {
    if (i != joined) {
      EXPECT_TRUE(ApproxEqual(g.node(i).estimate, before[i])) << i;
    }
  }
  EXPECT_EQ(g.NumComponents(), 2u);
}

TEST(PoseGraphTest, FirstPriorReplacesTheAnchorAndMovesTheComponentOntoIt) {
  PoseGraph g;
  for (uint32_t i = 0; i < 3; ++i) ASSERT_TRUE(g.AddNode({0, i}, Pose2(i, 0, 0)).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(1, 0, 0), kInfo).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kOdometry, {0, 1}, {0, 2}, Pose2(1, 0, 0), kInfo).ok());
  EXPECT_EQ(g.Anchors().size(), 1u);
  const Pose2 prior(10, 5, M_PI / 2);
  ASSERT_TRUE(g.AddPrior({0, 1}, prior, kInfo).ok());
  EXPECT_TRUE(g.Anchors().empty());
  EXPECT_FALSE(g.AnchorOf(0).has_value());
  EXPECT_TRUE(g.ComponentHasPrior(2));
  EXPECT_TRUE(ApproxEqual(g.node(1).estimate, prior));
  EXPECT_TRUE(ApproxEqual(g.node(2).estimate, Pose2(10, 6, M_PI / 2)));
  EXPECT_NEAR(TotalChi2(g), 0.0, 1e-18);
}

TEST(PoseGraphTest, WithoutAlignmentEstimatesStayAsGiven) {
  PoseGraph g(PoseGraph::Options{.align_components_on_merge = false});
  ASSERT_TRUE(g.AddNode({0, 0}, Pose2()).ok());
  ASSERT_TRUE(g.AddNode({0, 5}, Pose2(7, 7, 1)).ok());
  ASSERT_TRUE(g.AddEdge(EdgeKind::kLoopClosure, {0, 0}, {0, 5}, Pose2(1, 0, 0), kInfo).ok());
  EXPECT_TRUE(ApproxEqual(g.node(1).estimate, Pose2(7, 7, 1)));
  EXPECT_NEAR(TotalChi2(g),
              RelativePoseError(Pose2(), Pose2(7, 7, 1), Pose2(1, 0, 0)).squaredNorm(), 1e-12);
}

bool SamePose(const Pose2& a, const Pose2& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.theta_rad == b.theta_rad;
}

// Everything a solve or a write-back reads, compared between two graphs.
void ExpectSameGraph(const PoseGraph& a, const PoseGraph& b) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  for (size_t i = 0; i < a.num_nodes(); ++i) {
    EXPECT_EQ(a.node(i).key, b.node(i).key);
    EXPECT_TRUE(SamePose(a.node(i).estimate, b.node(i).estimate)) << i;
    EXPECT_EQ(a.FindNode(a.node(i).key), b.FindNode(a.node(i).key));
    EXPECT_EQ(a.EdgesOf(i), b.EdgesOf(i)) << i;
    EXPECT_EQ(a.ComponentOf(i), b.ComponentOf(i)) << i;
    EXPECT_EQ(a.AnchorOf(i), b.AnchorOf(i)) << i;
    EXPECT_EQ(a.ComponentHasPrior(i), b.ComponentHasPrior(i)) << i;
  }
  for (size_t e = 0; e < a.num_edges(); ++e) {
    EXPECT_EQ(a.edges()[e].kind, b.edges()[e].kind);
    EXPECT_EQ(a.edges()[e].from, b.edges()[e].from);
    EXPECT_EQ(a.edges()[e].to, b.edges()[e].to);
    EXPECT_TRUE(SamePose(a.edges()[e].measurement, b.edges()[e].measurement));
    EXPECT_EQ(a.edges()[e].information, b.edges()[e].information);
  }
  EXPECT_EQ(a.NumComponents(), b.NumComponents());
  EXPECT_EQ(a.Anchors(), b.Anchors());
}

TEST(PoseGraphTest, CatchUpEqualsAFreshCopy) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseGraph live;
  PoseGraph copy;
  // Three robots growing in turns, one with a prior, loop closures between and within them
  // (merges that move components), with the copy caught up after every few changes.
  std::vector<uint32_t> next(3, 0);
  for (int step = 0; step < 300; ++step) {
    const uint32_t r = static_cast<uint32_t>(step % 3);
    const uint32_t i = next[r]++;
    ASSERT_TRUE(live.AddNode({r, i}, Pose2(u(rng), u(rng), u(rng))).ok());
    if (i == 0 && r == 1) {
      ASSERT_TRUE(live.AddPrior({r, 0}, Pose2(5, 5, 0), kInfo).ok());
    }
    if (i > 0) {
      ASSERT_TRUE(
          live.AddEdge(EdgeKind::kOdometry, {r, i - 1}, {r, i}, Pose2(1, 0, 0.1), kInfo).ok());
    }
    if (step % 7 == 6) {
      const uint32_t other = static_cast<uint32_t>((r + 1 + step % 2) % 3);
      if (next[other] > 0) {
        ASSERT_TRUE(live.AddEdge(EdgeKind::kLoopClosure, {other, next[other] / 2}, {r, i},
                                 Pose2(0.1, 0, 0), kInfo)
                        .ok());
      }
    }
    if (step % 11 == 0) {
      // A write-back: estimates of old nodes change without the graph growing.
      std::vector<Pose2> estimates = live.Estimates();
      for (Pose2& p : estimates) p.x_m += 0.01;
      live.SetEstimates(estimates);
    }
    if (step % 5 == 4) {
      if (step % 10 == 4) copy.ReserveHeadroom(3, 6);
      ASSERT_TRUE(copy.CatchUp(live));
      ExpectSameGraph(copy, live);
    }
  }
  ASSERT_TRUE(copy.CatchUp(live));
  ExpectSameGraph(copy, live);
  copy.ReserveHeadroom(1000, 2000);
  ExpectSameGraph(copy, live);
  ASSERT_TRUE(copy.CatchUp(live)) << "nothing new is a prefix too";
  ExpectSameGraph(copy, live);
}

TEST(PoseGraphTest, CatchUpRefusesAGraphItIsNotAPrefixOf) {
  PoseGraph a, b;
  ASSERT_TRUE(a.AddNode({0, 0}, Pose2()).ok());
  ASSERT_TRUE(a.AddNode({0, 1}, Pose2()).ok());
  ASSERT_TRUE(b.AddNode({1, 0}, Pose2()).ok());
  ASSERT_TRUE(b.AddNode({1, 1}, Pose2()).ok());
  ASSERT_TRUE(b.AddNode({1, 2}, Pose2()).ok());
  EXPECT_FALSE(a.CatchUp(b)) << "other keys";
  EXPECT_EQ(a.num_nodes(), 2u) << "unchanged";
  PoseGraph smaller;
  ASSERT_TRUE(smaller.AddNode({0, 0}, Pose2()).ok());
  EXPECT_FALSE(a.CatchUp(smaller)) << "this is larger";
  PoseGraph c = a;
  ASSERT_TRUE(a.AddEdge(EdgeKind::kOdometry, {0, 0}, {0, 1}, Pose2(1, 0, 0), kInfo).ok());
  ASSERT_TRUE(c.AddEdge(EdgeKind::kLoopClosure, {0, 1}, {0, 0}, Pose2(1, 0, 0), kInfo).ok());
  EXPECT_FALSE(c.CatchUp(a)) << "other edges";
}

}  // namespace
}  // namespace tagfleet::slam
