#include "io/number_format.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace tagfleet::io {
namespace {

TEST(FormatDoubleTest, ShortestForms) {
  EXPECT_EQ(FormatDouble(12.5), "12.5");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(-3.0), "-3");
  EXPECT_EQ(FormatDouble(1e-7), "1e-07");
}

TEST(FormatDoubleTest, RoundTripsRandomBitPatterns) {
  std::mt19937_64 rng(42);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v)) continue;
    const ParsedDouble back = ParseFiniteDouble(FormatDouble(v));
    ASSERT_EQ(back.error, NumberError::kNone) << FormatDouble(v);
    ASSERT_EQ(std::bit_cast<uint64_t>(back.value), std::bit_cast<uint64_t>(v)) << FormatDouble(v);
    ++checked;
  }
  EXPECT_GT(checked, 19000);
}

TEST(FormatDoubleTest, RoundTripsExtremes) {
  for (double v :
       {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(), 0.0, -0.0}) {
    const ParsedDouble back = ParseFiniteDouble(FormatDouble(v));
    ASSERT_EQ(back.error, NumberError::kNone) << FormatDouble(v);
    EXPECT_EQ(std::bit_cast<uint64_t>(back.value), std::bit_cast<uint64_t>(v));
  }
}

TEST(ParseFiniteDoubleTest, AcceptsCommonSpellings) {
  EXPECT_EQ(ParseFiniteDouble("3").value, 3.0);
  EXPECT_EQ(ParseFiniteDouble("+2.5").value, 2.5);
  EXPECT_EQ(ParseFiniteDouble("-0.125").value, -0.125);
  EXPECT_EQ(ParseFiniteDouble("1E3").value, 1000.0);
  EXPECT_EQ(ParseFiniteDouble(".5").value, 0.5);
}

TEST(ParseFiniteDoubleTest, RejectsNonNumbers) {
  for (const char* text : {"abc", "1.5x", "1,5", "--1", "+-1", "+", "0x10", " 1", "1 ", "e5"}) {
    EXPECT_EQ(ParseFiniteDouble(text).error, NumberError::kNotANumber) << text;
  }
  EXPECT_EQ(ParseFiniteDouble("").error, NumberError::kEmpty);
}

TEST(ParseFiniteDoubleTest, RejectsNonFiniteAndOutOfRange) {
  for (const char* text : {"nan", "NaN", "inf", "-inf", "infinity", "+inf"}) {
    EXPECT_EQ(ParseFiniteDouble(text).error, NumberError::kNotFinite) << text;
  }
  EXPECT_EQ(ParseFiniteDouble("1e400").error, NumberError::kOutOfRange);
  EXPECT_EQ(ParseFiniteDouble("-1e400").error, NumberError::kOutOfRange);
  EXPECT_NE(DescribeNumberError(NumberError::kNotFinite, "nan").find("\"nan\" is not finite"),
            std::string::npos);
}

}  // namespace
}  // namespace tagfleet::io
