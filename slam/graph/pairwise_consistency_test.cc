#include "slam/graph/pairwise_consistency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

// A 10 m square at 0.5 m steps: robot 0 drives it twice, robot 1 once, each with drifting
// odometry in its own frame. Node i of any lap is the same place with the same heading.
struct Fleet {
  static constexpr int kPerLap = 80;
  PoseGraph graph;

  static Pose2 Truth(int i) { return testing::SquareLapPose(i, kPerLap); }
  Fleet() {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    for (uint32_t robot = 0; robot < 2; ++robot) {
      const int laps = robot == 0 ? 2 : 1;
      Pose2 odo;
      EXPECT_TRUE(graph.AddNode({robot, 0}, odo).ok());
      for (int i = 1; i < laps * kPerLap; ++i) {
        Pose2 inc = Truth(i - 1).Between(Truth(i));
        inc.theta_rad += 0.002 + 0.001 * n(rng);
        inc.x_m += 0.005 * n(rng);
        odo = odo * inc;
        const uint32_t k = static_cast<uint32_t>(i);
        EXPECT_TRUE(graph.AddNode({robot, k}, odo).ok());
        EXPECT_TRUE(graph
                        .AddEdge(EdgeKind::kOdometry, {robot, k - 1}, {robot, k}, inc,
                                 testing::DiagonalInformation(0.02, 0.01))
                        .ok());
      }
    }
  }
  Status Close(NodeKey a, NodeKey b, const Pose2& z = Pose2::Identity()) {
    return graph.AddEdge(EdgeKind::kLoopClosure, a, b, z, testing::DiagonalInformation(0.3, 0.1));
  }
};

TEST(PairwiseConsistencyTest, KeepsEveryRightClosure) {
  Fleet f;
  for (uint32_t i = 0; i < Fleet::kPerLap; i += 4) {
    ASSERT_TRUE(f.Close({0, i}, {0, i + Fleet::kPerLap}).ok());
    ASSERT_TRUE(f.Close({0, i + 1}, {1, i + 1}).ok());
  }
  auto r = SelectPairwiseConsistentClosures(f.graph);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->rejected.empty());
  EXPECT_EQ(r->kept.size(), 40u);
  EXPECT_GT(r->pairs_tested, 0u);
  EXPECT_EQ(r->pairs_inconsistent, 0u);
}

TEST(PairwiseConsistencyTest, RejectsFlipsAndAnAgreeingGroupWithinAndAcrossRobots) {
  Fleet f;
  for (uint32_t i = 0; i < Fleet::kPerLap; i += 4) {
    ASSERT_TRUE(f.Close({0, i}, {0, i + Fleet::kPerLap}).ok());
    ASSERT_TRUE(f.Close({0, i + 1}, {1, i + 1}).ok());
    // Some from robot 1 to robot 0, so that pairs must be turned round to share chains.
    ASSERT_TRUE(f.Close({1, i + 2}, {0, i + 2 + Fleet::kPerLap}).ok());
  }
  const size_t first_wrong = f.graph.num_edges();
  // Right place, heading wrong by pi.
  ASSERT_TRUE(f.Close({0, 14}, {0, 14 + Fleet::kPerLap}, Pose2(0, 0, M_PI)).ok());
  ASSERT_TRUE(f.Close({0, 54}, {1, 54}, Pose2(0, 0, M_PI)).ok());
  // A group that agrees with itself: robot 1's side 2 (nodes 40..59) taken for robot 0's side 0,
  // and robot 0's lap-2 side 1 taken for its lap-1 side 3.
  for (uint32_t k = 41; k < 59; k += 3) ASSERT_TRUE(f.Close({0, k - 40}, {1, k}).ok());
  for (uint32_t k = 21; k < 39; k += 3)
    ASSERT_TRUE(f.Close({0, k + 40}, {0, k + Fleet::kPerLap}).ok());
  const size_t wrong = f.graph.num_edges() - first_wrong;

  auto r = SelectPairwiseConsistentClosures(f.graph);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->rejected.size(), wrong);
  for (size_t k = 0; k < wrong; ++k) EXPECT_EQ(r->rejected[k], first_wrong + k);
  for (size_t c : r->rejected_conflicts) EXPECT_GT(c, 0u);
  EXPECT_GT(r->pairs_inconsistent, 0u);
}

TEST(PairwiseConsistencyTest, PairsWithoutACycleCountAsConsistent) {
  Fleet f;
  // One inter-robot closure, wrong by 5 m, and intra-robot ones: no pair shares both chains.
  ASSERT_TRUE(f.Close({0, 10}, {1, 30}).ok());
  for (uint32_t i = 0; i < Fleet::kPerLap; i += 8)
    ASSERT_TRUE(f.Close({0, i}, {0, i + Fleet::kPerLap}).ok());
  auto r = SelectPairwiseConsistentClosures(f.graph);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->rejected.empty());
  EXPECT_FALSE(PairwiseConsistencyOptions{.max_seeds = 0}.Validate().ok());
  PoseGraph empty;
  auto none = SelectPairwiseConsistentClosures(empty);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->kept.empty());
}

}  // namespace
}  // namespace tagfleet::slam
