#include "slam/graph/sequential_closure_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

struct Laps : testing::SquareLaps {
  Laps() : SquareLaps(3, 9) {}
};

OptimizerOptions Robust() { return testing::CauchyOptions(); }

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
