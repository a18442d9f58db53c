#include "sim/smooth_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/pose2.h"

namespace tagfleet::sim {
namespace {

TEST(SmoothPathTest, StraightPolylineKeepsItsLength) {
  const SmoothPath p = SmoothPath::FromPolyline({{0, 0}, {2, 0}, {5, 0}}, 0.6);
  EXPECT_NEAR(p.length_m(), 5.0, 1e-12);
  const auto s = p.At(3.5);
  EXPECT_NEAR(s.position_m.x(), 3.5, 1e-12);
  EXPECT_NEAR(s.position_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.point_s_m()[1], 2.0, 1e-12);
}

TEST(SmoothPathTest, CornerIsRoundedWithContinuousPositionAndHeading) {
  const double r = 0.6;
  const SmoothPath p = SmoothPath::FromPolyline({{0, 0}, {4, 0}, {4, 3}}, r);
  // A quarter circle replaces two tangent lengths r: saves (2 - pi/2) r.
  EXPECT_NEAR(p.length_m(), 7.0 - (2.0 - M_PI / 2.0) * r, 1e-9);
  const auto end = p.At(p.length_m());
  EXPECT_NEAR(end.position_m.x(), 4.0, 1e-9);
  EXPECT_NEAR(end.position_m.y(), 3.0, 1e-9);
  EXPECT_NEAR(end.heading_rad, M_PI / 2.0, 1e-9);
  const double ds = 0.001;
  for (double s = ds; s <= p.length_m(); s += ds) {
    const auto a = p.At(s - ds), b = p.At(s);
    ASSERT_NEAR((b.position_m - a.position_m).norm(), ds, 1e-6) << s;
    ASSERT_LE(std::abs(slam::WrapAngle(b.heading_rad - a.heading_rad)), ds / r + 1e-9) << s;
  }
}

TEST(SmoothPathTest, FilletShrinksOnShortSegments) {
  const SmoothPath p = SmoothPath::FromPolyline({{0, 0}, {0.4, 0}, {0.4, 0.4}}, 1.0);
  // Tangent length limited to half of 0.4 m: radius 0.2 m.
  EXPECT_NEAR(p.length_m(), 0.8 - (2.0 - M_PI / 2.0) * 0.2, 1e-9);
  EXPECT_NEAR(std::abs(p.At(0.4).curvature_per_m), 5.0, 1e-9);
}

TEST(SmoothPathTest, DuplicatePointsAreDropped) {
  const SmoothPath p = SmoothPath::FromPolyline({{0, 0}, {1, 0}, {1, 0}, {2, 0}}, 0.5);
  EXPECT_NEAR(p.length_m(), 2.0, 1e-12);
  EXPECT_EQ(p.point_s_m().size(), 3u);
}

}  // namespace
}  // namespace tagfleet::sim
