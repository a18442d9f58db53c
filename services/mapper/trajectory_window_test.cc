#include "services/mapper/trajectory_window.h"

#include <gtest/gtest.h>

namespace tagfleet::mapper {
namespace {

transport::TrajectoryMsg Numbered(int n, uint32_t omitted) {
  transport::TrajectoryMsg m;
  m.robot = "r1";
  m.omitted_nodes = omitted;
  for (int i = 0; i < n; ++i) {
    m.nodes.stamps_s.push_back(i);
    m.nodes.poses.emplace_back(i, 0, 0);
  }
  return m;
}

TEST(TrajectoryWindowTest, KeepsTheNewestAndCountsTheRest) {
  transport::TrajectoryMsg m = Numbered(10, 5);
  KeepNewestNodes(m, 3);
  ASSERT_EQ(m.nodes.size(), 3u);
  EXPECT_EQ(m.nodes.stamps_s.front(), 7.0);
  EXPECT_EQ(m.nodes.poses.back().x_m, 9.0);
  EXPECT_EQ(m.omitted_nodes, 12u);  // 5 left out already, 7 more now.

  transport::TrajectoryMsg short_one = Numbered(2, 0);
  KeepNewestNodes(short_one, 3);
  EXPECT_EQ(short_one.nodes.size(), 2u);
  EXPECT_EQ(short_one.omitted_nodes, 0u);

  transport::TrajectoryMsg latest_only = Numbered(4, 0);
  KeepNewestNodes(latest_only, 0);
  EXPECT_TRUE(latest_only.nodes.empty());
  EXPECT_EQ(latest_only.omitted_nodes, 4u);
}

}  // namespace
}  // namespace tagfleet::mapper
