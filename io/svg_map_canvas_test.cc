#include "io/svg_map_canvas.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <regex>

#include "io/svg_test_util.h"

namespace tagfleet::io {
namespace {

using testing::CheckXml;
using ::testing::HasSubstr;

// Every cx/cy of a circle in the document.
std::vector<Eigen::Vector2d> CircleCentres(const std::string& svg) {
  std::vector<Eigen::Vector2d> out;
  const std::regex circle(R"re(<circle cx="([-0-9.]+)" cy="([-0-9.]+)")re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), circle); it != std::sregex_iterator();
       ++it) {
    out.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return out;
}

double Attribute(const std::string& svg, const std::string& name) {
  const std::regex re("<svg[^>]* " + name + "=\"([0-9.]+)\"");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(svg, m, re)) << name;
  return m.empty() ? 0.0 : std::stod(m[1]);
}

TEST(SvgMapCanvasTest, FitsEverythingInsideTheViewWithYUp) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-500.0, 500.0);
  for (int trial = 0; trial < 20; ++trial) {
    SvgMapCanvas::Options options;
    options.legend_width_px = 0.0;
    options.axes = false;
    options.scale_bar = false;
    SvgMapCanvas canvas(options);
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < 30; ++i) points.emplace_back(coord(rng), coord(rng) * 0.1);
    for (const auto& p : points) canvas.Marker(p, 1.0, SvgStyle{"none", "#000", 1, 1, ""});
    const std::string svg = canvas.Render();
    ASSERT_EQ(CheckXml(svg).error, "");
    const double width = Attribute(svg, "width");
    const double height = Attribute(svg, "height");
    const auto centres = CircleCentres(svg);
    ASSERT_EQ(centres.size(), points.size());
    for (size_t i = 0; i < centres.size(); ++i) {
      EXPECT_GE(centres[i].x(), 0.0);
      EXPECT_LE(centres[i].x(), width);
      EXPECT_GE(centres[i].y(), 0.0);
      EXPECT_LE(centres[i].y(), height);
      // Same scale on both axes, and y grows upwards.
      if (i > 0) {
        const Eigen::Vector2d dm = points[i] - points[0];
        const Eigen::Vector2d dp = centres[i] - centres[0];
        if (std::abs(dm.x()) > 50.0 && std::abs(dm.y()) > 5.0) {
          EXPECT_NEAR(dp.x() / dm.x(), -dp.y() / dm.y(), 0.05 * std::abs(dp.x() / dm.x()));
        }
      }
    }
  }
}

TEST(SvgMapCanvasTest, DrawsAxesScaleBarLegendAndTitle) {
  SvgMapCanvas::Options options;
  options.title = "supermarket <seed 1>";
  SvgMapCanvas canvas(options);
  canvas.Rect({0, 0}, {2, 10}, SvgStyle{"#000", "#ccc", 1, 1, ""});
  canvas.Polyline({{-1, -1}, {20, -1}, {20, 12}}, SvgStyle{"#f00", "none", 2, 1, ""});
  canvas.AddLegend("robot r1", SvgStyle{"none", "#f00", 1, 1, ""}, LegendMark::kBox);
  canvas.AddLegend("GT", SvgStyle{"#000", "none", 1, 1, ""}, LegendMark::kLine);
  canvas.AddLegendNote("ODO aligned to GT per robot");
  const std::string svg = canvas.Render();
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("polyline"), 1);
  EXPECT_THAT(xml.texts, ::testing::Contains("supermarket &lt;seed 1&gt;"));
  EXPECT_THAT(xml.texts, ::testing::Contains("robot r1"));
  EXPECT_THAT(xml.texts, ::testing::Contains("ODO aligned to GT per robot"));
  EXPECT_THAT(xml.texts, ::testing::Contains("x [m]"));
  EXPECT_THAT(xml.texts, ::testing::Contains("5 m"));  // Scale bar of a ~22 m wide map.
  EXPECT_THAT(svg, HasSubstr("class=\"legend\""));
  EXPECT_THAT(svg, HasSubstr("class=\"axes\""));
}

TEST(SvgMapCanvasTest, EmptyCanvasStillRenders) {
  SvgMapCanvas canvas(SvgMapCanvas::Options{});
  EXPECT_EQ(CheckXml(canvas.Render()).error, "");
}

}  // namespace
}  // namespace tagfleet::io
