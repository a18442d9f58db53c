#include "io/svg_document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "io/svg_test_util.h"

namespace tagfleet::io {
namespace {

using testing::CheckXml;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(EscapeXmlTest, EscapesMarkupAndDropsControlBytes) {
  EXPECT_EQ(EscapeXml("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(EscapeXml(std::string("x\x01y\x1fz", 5)), "xyz");
}

TEST(SvgDocumentTest, EmitsEachElementWellFormed) {
  SvgDocument doc(200, 100);
  const SvgStyle style{"#123456", "none", 1.5, 0.5, "4 2"};
  doc.BeginGroup("shapes");
  doc.Rect(1, 2, 30, 40, style);
  doc.Line(0, 0, 10, 10, style);
  const std::vector<Eigen::Vector2d> points = {{0, 0}, {5.126, 6.5}, {10, 0}};
  doc.Polyline(points, style);
  doc.Circle(50, 50, 3, style);
  doc.Text(10, 90, "r1 <&> \"quoted\"", SvgTextStyle{12, "#000", "middle", true, -90});
  doc.EndGroup();
  const std::string svg = doc.Render();
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("svg"), 1);
  EXPECT_EQ(xml.element_count.at("g"), 1);
  EXPECT_EQ(xml.element_count.at("rect"), 2);  // The white background and ours.
  EXPECT_EQ(xml.element_count.at("line"), 1);
  EXPECT_EQ(xml.element_count.at("polyline"), 1);
  EXPECT_EQ(xml.element_count.at("circle"), 1);
  ASSERT_EQ(xml.texts.size(), 1u);
  EXPECT_EQ(xml.texts[0], "r1 &lt;&amp;&gt; &quot;quoted&quot;");
  EXPECT_THAT(svg, HasSubstr("points=\"0,0 5.13,6.5 10,0\""));
  EXPECT_THAT(svg, HasSubstr("viewBox=\"0 0 200 100\""));
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray=\"4 2\""));
  EXPECT_THAT(svg, HasSubstr("transform=\"rotate(-90 10 90)\""));
}

TEST(SvgDocumentTest, DropsNonFiniteCoordinates) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SvgDocument doc(10, 10);
  doc.Circle(nan, 1, 1, {});
  doc.Rect(0, std::numeric_limits<double>::infinity(), 1, 1, {});
  const std::vector<Eigen::Vector2d> points = {{0, 0}, {nan, 1}, {2, 2}};
  doc.Polyline(points, {});
  const std::string svg = doc.Render();
  EXPECT_EQ(CheckXml(svg).error, "");
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
  EXPECT_THAT(svg, Not(HasSubstr("inf")));
  EXPECT_THAT(svg, Not(HasSubstr("<circle")));
  EXPECT_THAT(svg, HasSubstr("points=\"0,0 2,2\""));
}

TEST(SvgDocumentTest, ClosesOpenGroupsAndClipsGroups) {
  SvgDocument doc(10, 10);
  doc.BeginGroup("a");
  doc.BeginClippedGroup("b", 0, 0, 5, 5);
  doc.EndGroup();
  doc.BeginGroup("c");
  const std::string svg = doc.Render();
  const auto xml = CheckXml(svg);
  ASSERT_EQ(xml.error, "") << svg;
  EXPECT_EQ(xml.element_count.at("g"), 3);
  EXPECT_EQ(xml.element_count.at("clipPath"), 1);
  EXPECT_THAT(svg, HasSubstr("clip-path=\"url(#clip0)\""));
}

TEST(XmlCheckTest, CatchesMalformedDocuments) {
  EXPECT_NE(CheckXml("<svg><g></svg>").error, "");
  EXPECT_NE(CheckXml("<svg><text>a < b</text></svg>").error, "");
  EXPECT_NE(CheckXml("<svg x=1/>").error, "");
  EXPECT_NE(CheckXml("<svg/><svg/>").error, "");
  EXPECT_EQ(CheckXml("<svg a=\"1\"><g/></svg>").error, "");
}

}  // namespace
}  // namespace tagfleet::io
