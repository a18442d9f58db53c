#include "io/svg_chart.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/svg_test_util.h"

namespace tagfleet::io {
namespace {

using testing::CheckXml;
using ::testing::Contains;
using ::testing::HasSubstr;

std::vector<ChartSeries> Fig3LikeSeries() {
  ChartSeries term{"S_term", {}, {}, {}, "", false, true};
  ChartSeries seq{"S_seq", {}, {}, {}, "", true, true};
  for (int i = 1; i <= 9; ++i) {
    const double threshold = 0.1 * i;
    term.x.push_back(threshold);
    term.y.push_back(0.5 + 0.1 * std::sin(i));
    term.y_error.push_back(0.05 * i);
    seq.x.push_back(threshold);
    seq.y.push_back(0.8 - 0.02 * i);
  }
  return {term, seq};
}

TEST(RenderLineChartTest, DrawsSeriesErrorBarsAxesAndLegend) {
  ChartOptions options;
  options.title = "Residual error vs threshold";
  options.x_label = "similarity threshold";
  options.y_label = "mean residual [m]";
  const auto series = Fig3LikeSeries();
  const std::string svg = RenderLineChart(options, series);
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("polyline"), 2);
  // 18 markers in the plot and 2 in the legend.
  EXPECT_EQ(xml.element_count.at("circle"), 20);
  EXPECT_THAT(xml.texts, Contains("S_term"));
  EXPECT_THAT(xml.texts, Contains("S_seq"));
  EXPECT_THAT(xml.texts, Contains("similarity threshold"));
  EXPECT_THAT(xml.texts, Contains("mean residual [m]"));
  EXPECT_THAT(xml.texts, Contains("0.4"));  // An x tick.
  EXPECT_THAT(xml.texts, Contains("0.0"));  // y axis starts at zero for non-negative data.
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray=\"6 4\""));
  // Nine error bars of three lines each, plus the grid, ticks and axes.
  EXPECT_GE(xml.element_count.at("line"), 27);
}

TEST(RenderLineChartTest, NonFiniteValuesBreakTheLine) {
  ChartSeries s{"gap", {1, 2, 3, 4, 5}, {1, 2, std::numeric_limits<double>::quiet_NaN(), 4, 5},
                {},    "#000",          false,
                false};
  const std::string svg = RenderLineChart(ChartOptions{}, std::span<const ChartSeries>(&s, 1));
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("polyline"), 2);
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("nan")));
}

TEST(RenderLineChartTest, FixedRangesClipAndEmptyChartRenders) {
  ChartOptions options;
  options.y_min = 0.0;
  options.y_max = 0.5;
  const auto series = Fig3LikeSeries();
  const std::string svg = RenderLineChart(options, series);
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "");
  EXPECT_EQ(xml.element_count.at("clipPath"), 2);
  EXPECT_EQ(CheckXml(RenderLineChart(ChartOptions{}, {})).error, "");
}

}  // namespace
}  // namespace tagfleet::io
