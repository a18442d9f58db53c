#include "method/progress_bar.h"

#include <gtest/gtest.h>

namespace tagfleet::method {
namespace {

TEST(FormatProgressBarTest, FillsInProportionAndEstimatesTheRest) {
  const std::string half = FormatProgressBar(50, 100, 30.0, "runs", 10);
  EXPECT_EQ(half.rfind("[#####.....]  50% 50/100 runs, 0:30 elapsed, ~0:30 left", 0), 0u) << half;
  const std::string done = FormatProgressBar(100, 100, 3725.0, "runs", 10);
  EXPECT_EQ(done, "[##########] 100% 100/100 runs, 1:02:05 elapsed");
  const std::string none = FormatProgressBar(0, 100, 1.0, "runs", 4);
  EXPECT_EQ(none, "[....]   0% 0/100 runs, 0:01 elapsed");
  // Nothing to do counts as done, and overshoot is clamped.
  EXPECT_EQ(FormatProgressBar(0, 0, 0.0, "runs", 2), "[##] 100% 0/0 runs, 0:00 elapsed");
  EXPECT_EQ(FormatProgressBar(5, 4, 0.0, "runs", 2).substr(0, 9), "[##] 100%");
}

}  // namespace
}  // namespace tagfleet::method
