#include "slam/graph/closure_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

struct Loop : testing::SquareLaps {
  Loop() : SquareLaps(2, 11) {}
};

OptimizerOptions Robust() { return testing::CauchyOptions(); }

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
