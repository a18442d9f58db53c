#include "slam/eval/error_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace tagfleet::slam {
namespace {

TEST(ErrorStatsTest, EmptyIsZero) {
  const ErrorStats s = ComputeErrorStats({}, {});
  EXPECT_EQ(s.num_nodes, 0u);
  EXPECT_EQ(s.mean_m, 0.0);
  EXPECT_EQ(s.rmse_m, 0.0);
  EXPECT_EQ(s.max_m, 0.0);
}

TEST(ErrorStatsTest, KnownValues) {
  const std::vector<double> r = {3.0, 4.0, 0.0, 1.0};
  const std::vector<double> h = {-0.5, 0.25, 0.0, 0.25};
  const ErrorStats s = ComputeErrorStats(r, h);
  EXPECT_EQ(s.num_nodes, 4u);
  EXPECT_DOUBLE_EQ(s.mean_m, 2.0);
  EXPECT_DOUBLE_EQ(s.rmse_m, std::sqrt(26.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.max_m, 4.0);
  EXPECT_DOUBLE_EQ(s.heading_mean_abs_rad, 0.25);
}

TEST(ErrorStatsTest, MeanAtMostRmseAtMostMax) {
  std::mt19937 rng(1);
  std::exponential_distribution<double> residual(1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> r(1 + trial % 40);
    for (double& v : r) v = residual(rng);
    const ErrorStats s = ComputeErrorStats(r, {});
    EXPECT_LE(s.mean_m, s.rmse_m + 1e-12);
    EXPECT_LE(s.rmse_m, s.max_m + 1e-12);
    EXPECT_GE(s.mean_m, 0.0);
  }
}

}  // namespace
}  // namespace tagfleet::slam
