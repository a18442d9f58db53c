#include "io/start_pose.h"

#include <gtest/gtest.h>

namespace tagfleet::io {
namespace {

TEST(StartPoseTest, ParsesAndFormatsBack) {
  const StatusOr<StartPose> p = ParseStartPose("dock-3=1.5,-2,0.25");
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->robot, "dock-3");
  EXPECT_EQ(p->pose.x_m, 1.5);
  EXPECT_EQ(p->pose.y_m, -2.0);
  EXPECT_EQ(p->pose.theta_rad, 0.25);
  const StatusOr<StartPose> back = ParseStartPose(FormatStartPose(*p));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->robot, p->robot);
  EXPECT_TRUE(slam::ApproxEqual(back->pose, p->pose, 0.0, 0.0));
}

TEST(StartPoseTest, RefusesMalformedTextSayingWhy) {
  for (const char* bad : {"", "r1", "=1,2,3", "r 1=1,2,3", "r1=1,2", "r1=1,2,3,4", "r1=1,,3",
                          "r1=1,2,", "r1=1,2,x", "r1=nan,2,3", "r1=1,2,3m", "r1=inf,0,0"}) {
    const StatusOr<StartPose> p = ParseStartPose(bad);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(p.status().message().find(std::string("\"") + bad + "\""), std::string::npos)
        << p.status().message();
  }
  EXPECT_NE(ParseStartPose("r1=1,2,x").status().message().find("\"x\" is not a finite number"),
            std::string::npos);
  EXPECT_NE(ParseStartPose("r 1=1,2,3").status().message().find("robot id \"r 1\" is not valid"),
            std::string::npos);
}

TEST(StartPoseTest, RefusesValuesOutsideTheRangesAndEscapesBytes) {
  EXPECT_EQ(ParseStartPose("r1=1e308,0,0").status().message(),
            "start pose \"r1=1e308,0,0\": 1e+308 is outside [-1e6, 1e6] m");
  EXPECT_EQ(ParseStartPose("r1=0,0,1e300").status().message(),
            "start pose \"r1=0,0,1e300\": 1e+300 is outside [-1e6, 1e6] rad");
  EXPECT_EQ(ParseStartPose("r1=0,0,\x1b[2J").status().message(),
            "start pose \"r1=0,0,\\x1b[2J\": \"\\x1b[2J\" is not a finite number");
}

}  // namespace
}  // namespace tagfleet::io
