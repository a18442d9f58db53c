#include "io/axis_ticks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tagfleet::io {
namespace {

// True if step is 1, 2 or 5 times a power of ten.
bool IsNice(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (std::abs(mantissa - m) < 1e-9) return true;
  }
  return false;
}

TEST(NiceTicksTest, RandomRangesGiveEvenNiceTicksInside) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> exponent(-4.0, 5.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> target(2, 12);
  for (int trial = 0; trial < 2000; ++trial) {
    const double span = std::pow(10.0, exponent(rng));
    const double lo = unit(rng) * span * 3.0;
    const double hi = lo + span;
    const int intervals = target(rng);
    const auto ticks = NiceTicks(lo, hi, intervals);
    const double step = NiceStep(span, intervals);
    ASSERT_TRUE(IsNice(step)) << step;
    ASSERT_GE(ticks.size(), 1u) << lo << " " << hi;
    EXPECT_LE(ticks.size(), static_cast<size_t>(2.5 * intervals) + 2);
    for (size_t i = 0; i < ticks.size(); ++i) {
      EXPECT_GE(ticks[i], lo - step * 1e-6);
      EXPECT_LE(ticks[i], hi + step * 1e-6);
      if (i > 0) {
        EXPECT_NEAR(ticks[i] - ticks[i - 1], step, step * 1e-6);
      }
    }
  }
}

TEST(NiceTicksTest, KnownRanges) {
  const auto unit = NiceTicks(0.0, 1.0, 5);
  ASSERT_EQ(unit.size(), 6u);
  for (size_t i = 0; i < unit.size(); ++i) EXPECT_NEAR(unit[i], 0.2 * i, 1e-15);
  EXPECT_EQ(NiceTicks(-3.0, 47.0, 5), (std::vector<double>{0.0, 10.0, 20.0, 30.0, 40.0}));
  EXPECT_TRUE(NiceTicks(1.0, 1.0, 5).empty());
}

TEST(FormatTickTest, DecimalsFollowTheStep) {
  EXPECT_EQ(FormatTick(10.0, 10.0), "10");
  EXPECT_EQ(FormatTick(0.4, 0.2), "0.4");
  EXPECT_EQ(FormatTick(0.25, 0.25), "0.25");
  EXPECT_EQ(FormatTick(0.05, 0.05), "0.05");
  EXPECT_EQ(FormatTick(-1.5, 0.5), "-1.5");
  EXPECT_EQ(FormatTick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(FormatTick(-1e-17, 1.0), "0");
}

}  // namespace
}  // namespace tagfleet::io
