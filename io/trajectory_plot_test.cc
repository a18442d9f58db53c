#include "io/trajectory_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/svg_test_util.h"

namespace tagfleet::io {
namespace {

using testing::CheckXml;
using ::testing::Contains;
using ::testing::HasSubstr;

TEST(RenderTrajectoryPlotTest, ShowsLayoutTagsAndEachRobotsPaths) {
  TrajectoryPlot plot;
  plot.title = "dataset";
  plot.layout = {{"rack", 0, 0, 1, 8}, {"rack", 3, 0, 4, 8}, {"wall", -1, -1, 10, -0.8}};
  for (int i = 0; i < 12; ++i) plot.tags_m.emplace_back(1.0, 0.5 + 0.6 * i);
  plot.paths = {{"r1", PathKind::kGroundTruth, {{2, 0}, {2, 8}, {5, 8}}},
                {"r1", PathKind::kOdometry, {{2, 0}, {2.2, 8.1}, {5.3, 8.4}}},
                {"r2", PathKind::kGroundTruth, {{6, 8}, {6, 0}}},
                {"r2", PathKind::kOdometry, {{6, 8}, {5.9, 0.2}}},
                {"r1", PathKind::kEstimate, {{2, 0}, {2.1, 8}, {5.1, 8}}},
                {"r2", PathKind::kEstimate, {{6, 8}, {6, 0.1}}}};
  plot.odometry_note = "odometry (aligned to GT per robot)";
  plot.estimate_note = "estimate (one alignment for all robots)";
  const std::string svg = RenderTrajectoryPlot(plot);
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("polyline"), 6);
  EXPECT_THAT(xml.texts, Contains("robot r1"));
  EXPECT_THAT(xml.texts, Contains("robot r2"));
  EXPECT_THAT(xml.texts, Contains("GT  ground truth (o start)"));
  EXPECT_THAT(xml.texts, Contains("ODO odometry (aligned to GT per robot)"));
  EXPECT_THAT(xml.texts, Contains("EST estimate (one alignment for all robots)"));
  EXPECT_THAT(svg, HasSubstr("class=\"GT robot-r2\""));
  EXPECT_THAT(svg, HasSubstr("class=\"EST robot-r1\""));
  // 12 tags, 2 start markers and the legend's tag dot.
  EXPECT_EQ(xml.element_count.at("circle"), 15);
  // Background, frame, 3 layout boxes, 2 robot swatches and the rack swatch.
  EXPECT_EQ(xml.element_count.at("rect"), 8);
  // Robots have different colours.
  EXPECT_THAT(svg, HasSubstr("stroke=\"#0072B2\""));
  EXPECT_THAT(svg, HasSubstr("stroke=\"#D55E00\""));
}

TEST(RenderTrajectoryPlotTest, LegendOnlyListsKindsPresent) {
  TrajectoryPlot plot;
  plot.paths = {{"a", PathKind::kGroundTruth, {{0, 0}, {1, 1}}}};
  const std::string svg = RenderTrajectoryPlot(plot);
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "");
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("ODO")));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("EST")));
  EXPECT_THAT(xml.texts, Contains("robot a"));
}

}  // namespace
}  // namespace tagfleet::io
