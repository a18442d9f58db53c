#include "slam/tagmap/trajectory_variance.h"

#include <gtest/gtest.h>

#include <vector>

namespace tagfleet::slam {
namespace {

ChainNoise Noise() {
  ChainNoise n;
  n.position_var_per_m = 0.001;
  n.heading_var_per_m = 1e-4;
  n.anchor_position_var_m2 = 0.01;
  return n;
}

TEST(TrajectoryVarianceTest, BridgeIsPinnedAtTheAnchorsAndWidestBetween) {
  std::vector<double> path;
  for (int i = 0; i <= 20; ++i) path.push_back(i);  // 1 m apart
  std::vector<char> anchored(path.size(), 0);
  anchored[0] = anchored[20] = 1;
  const auto v = ChainVariances(path, anchored, Noise());
  ASSERT_EQ(v.size(), path.size());
  EXPECT_DOUBLE_EQ(v[0].position_m2, 0.01);
  EXPECT_DOUBLE_EQ(v[20].position_m2, 0.01);
  // Mid-way the bridge's length is 10 * 10 / 20 = 5 m.
  EXPECT_NEAR(v[10].position_m2, 0.01 + 0.001 * 5 + 1e-4 * 125 / 3.0, 1e-12);
  EXPECT_NEAR(v[10].heading_rad2, 1e-4 * 5, 1e-12);
  for (int i = 1; i <= 10; ++i) EXPECT_GT(v[i].position_m2, v[i - 1].position_m2);
  for (int i = 10; i < 20; ++i) EXPECT_GT(v[i].position_m2, v[i + 1].position_m2);
  EXPECT_NEAR(v[3].position_m2, v[17].position_m2, 1e-12);
}

TEST(TrajectoryVarianceTest, OpenEndsGrowWithTheDistanceToTheNearestAnchor) {
  const std::vector<double> path = {0, 1, 2, 3, 4, 5, 6};
  std::vector<char> anchored(path.size(), 0);
  anchored[3] = 1;
  ChainNoise noise;
  noise.position_var_per_m = 0.002;
  const auto v = ChainVariances(path, anchored, noise);
  EXPECT_DOUBLE_EQ(v[3].position_m2, 0.0);
  EXPECT_DOUBLE_EQ(v[0].position_m2, 0.006);
  EXPECT_DOUBLE_EQ(v[6].position_m2, 0.006);
  EXPECT_DOUBLE_EQ(v[5].position_m2, 0.004);
}

TEST(TrajectoryVarianceTest, WithoutAnchorsTheFirstNodeFixesTheFrame) {
  const std::vector<double> path = {0, 2, 4};
  ChainNoise noise;
  noise.position_var_per_m = 0.01;
  const auto v = ChainVariances(path, std::vector<char>(3, 0), noise);
  EXPECT_DOUBLE_EQ(v[0].position_m2, 0.0);
  EXPECT_DOUBLE_EQ(v[2].position_m2, 0.04);
  EXPECT_TRUE(ChainVariances({}, {}, noise).empty());
}

}  // namespace
}  // namespace tagfleet::slam
