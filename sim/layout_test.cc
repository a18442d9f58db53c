#include "sim/layout.h"

#include <gtest/gtest.h>

#include "sim/scenarios.h"

namespace tagfleet::sim {
namespace {

Layout ScenarioLayout(const char* name) {
  StatusOr<ScenarioConfig> c = ScenarioByName(name);
  EXPECT_TRUE(c.ok());
  return c->layout;
}

TEST(LayoutTest, SupermarketIsAboutThePapersSizeWithLoops) {
  const Layout l = ScenarioLayout("supermarket");
  EXPECT_NEAR(l.FloorAreaM2(), 195.0, 5.0);
  EXPECT_EQ(l.graph.cols, 4);
  EXPECT_EQ(l.graph.rows, 3);
  // 3 x 2 blocks: six elementary loops.
  EXPECT_GT(l.TotalFaceLengthM(), 100.0);
  for (const auto& node : l.graph.nodes_m) EXPECT_FALSE(l.InsideObstacle(node));
}

TEST(LayoutTest, WarehouseHasLongParallelAislesAndCrossAisles) {
  const Layout l = ScenarioLayout("warehouse");
  EXPECT_EQ(l.graph.rows, 8);  // aisles
  EXPECT_EQ(l.graph.cols, 3);  // cross-aisles at both ends and the middle
  const double aisle_m =
      (l.graph.nodes_m[static_cast<size_t>(l.graph.Index(2, 0))] - l.graph.nodes_m[0]).norm();
  EXPECT_GE(aisle_m, 40.0);
  EXPECT_LE(aisle_m, 50.0);
  ASSERT_GE(l.dock_nodes.size(), 3u);
  EXPECT_NE(l.dock_nodes[0], l.dock_nodes[1]);
  EXPECT_NE(l.dock_nodes[1], l.dock_nodes[2]);
}

TEST(LayoutTest, CorridorIsTwentyEightByThreeMetres) {
  const Layout l = ScenarioLayout("corridor");
  EXPECT_DOUBLE_EQ(l.FloorAreaM2(), 84.0);
  ASSERT_EQ(l.faces.size(), 2u);
  EXPECT_DOUBLE_EQ(l.faces[0].length_m(), 28.0);
}

TEST(LayoutTest, PenetrationLossCountsEveryObstacleOnThePath) {
  GridLayoutSpec s;
  s.block_cols = 2;
  s.block_rows = 1;
  s.block_size_x_m = 2.0;
  s.block_size_y_m = 2.0;
  s.aisle_width_x_m = 1.0;
  s.aisle_width_y_m = 1.0;
  s.block_attenuation_db = 7.0;
  const Layout l = BuildGridLayout(s);
  // Blocks at x in [1, 3] and [4, 6], y in [1, 3].
  EXPECT_DOUBLE_EQ(l.PenetrationLossDb({0.5, 2.0}, {3.5, 2.0}), 7.0);
  EXPECT_DOUBLE_EQ(l.PenetrationLossDb({0.5, 2.0}, {6.5, 2.0}), 14.0);
  EXPECT_DOUBLE_EQ(l.PenetrationLossDb({0.5, 0.5}, {6.5, 0.5}), 0.0);  // along the aisle
  EXPECT_DOUBLE_EQ(l.PenetrationLossDb({3.5, 0.5}, {3.5, 3.5}), 0.0);  // between the blocks
}

}  // namespace
}  // namespace tagfleet::sim
