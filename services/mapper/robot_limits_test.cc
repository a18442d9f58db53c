#include "services/mapper/robot_limits.h"

#include <gtest/gtest.h>

#include <limits>

namespace tagfleet::mapper {
namespace {

using std::chrono::milliseconds;
using transport::RejectReason;

TEST(RobotLimitsTest, NewTagsAreBudgetedPerRobotAndARefusalChargesNothing) {
  RobotLimitOptions o;
  o.new_tags_per_s = 10.0;
  o.new_tags_burst = 100.0;
  o.inquiries_per_s = 0.0;  // Off: only the new tags count here.
  RobotLimits limits(o);
  const RobotLimits::Clock::time_point t0{};
  EXPECT_FALSE(limits.AdmitInquiry("r1", 60, t0));
  const transport::CheckResult refused = limits.AdmitInquiry("r1", 60, t0);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->reason, RejectReason::kOverLimit);
  EXPECT_NE(refused->detail.find("60 new EPCs"), std::string::npos) << refused->detail;
  EXPECT_FALSE(limits.AdmitInquiry("r1", 40, t0)) << "the refusal took nothing";
  EXPECT_FALSE(limits.AdmitInquiry("r1", 0, t0)) << "known tags only: always admitted";
  EXPECT_FALSE(limits.AdmitInquiry("r2", 100, t0)) << "r2 has its own budget";
  EXPECT_TRUE(limits.AdmitInquiry("r1", 1, t0));
  // 10 new tags a second: after 2 s r1 may add 20.
  EXPECT_TRUE(limits.AdmitInquiry("r1", 21, t0 + milliseconds(2000)));
  EXPECT_FALSE(limits.AdmitInquiry("r1", 20, t0 + milliseconds(2000)));
  EXPECT_EQ(limits.counters().limited_new_tags, 3u);
  EXPECT_EQ(limits.counters().limited_inquiry_rate, 0u);
}

TEST(RobotLimitsTest, InquiryRateIsPerRobot) {
  RobotLimitOptions o;
  o.inquiries_per_s = 2.0;
  o.inquiry_burst = 3.0;
  RobotLimits limits(o);
  const RobotLimits::Clock::time_point t0{};
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(limits.AdmitInquiry("r1", 0, t0));
  EXPECT_TRUE(limits.AdmitInquiry("r1", 0, t0));
  EXPECT_FALSE(limits.AdmitInquiry("r2", 0, t0));
  EXPECT_FALSE(limits.AdmitInquiry("r1", 0, t0 + milliseconds(500)));
  EXPECT_TRUE(limits.AdmitInquiry("r1", 0, t0 + milliseconds(600)));
  EXPECT_EQ(limits.counters().limited_inquiry_rate, 2u);
}

TEST(RobotLimitsTest, ARateRefusalDoesNotSpendTheNewTagBudget) {
  RobotLimitOptions o;
  o.inquiries_per_s = 1.0;
  o.inquiry_burst = 1.0;
  o.new_tags_per_s = 1.0;
  o.new_tags_burst = 10.0;
  RobotLimits limits(o);
  const RobotLimits::Clock::time_point t0{};
  EXPECT_FALSE(limits.AdmitInquiry("r1", 5, t0));
  EXPECT_TRUE(limits.AdmitInquiry("r1", 5, t0));  // Over the rate ...
  EXPECT_FALSE(limits.AdmitInquiry("r1", 5, t0 + milliseconds(1000)))
      << "... and the 5 tags were not charged for it";
}

TEST(RobotLimitsTest, RobotsBeyondTheTableAreRefusedAndNoLimitsMeansNoTable) {
  RobotLimitOptions o;
  o.max_robots = 1;
  RobotLimits limits(o);
  const RobotLimits::Clock::time_point t0{};
  EXPECT_FALSE(limits.AdmitInquiry("r1", 1, t0));
  EXPECT_TRUE(limits.AdmitInquiry("r2", 1, t0));
  o.new_tags_per_s = 0.0;
  o.inquiries_per_s = 0.0;
  RobotLimits none(o);
  EXPECT_FALSE(none.AdmitInquiry("r1", 1000000, t0));
  EXPECT_FALSE(none.AdmitInquiry("r2", 1000000, t0));
}

TEST(RobotLimitsTest, OptionsAreValidated) {
  RobotLimitOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.new_tags_per_s = -1.0;
  EXPECT_NE(o.Validate().message().find("--max-new-tags-per-s"), std::string::npos);
  o = RobotLimitOptions{};
  o.inquiry_burst = 0.5;
  EXPECT_NE(o.Validate().message().find("--inquiry-burst"), std::string::npos);
  o = RobotLimitOptions{};
  o.inquiries_per_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::mapper
