#include "sim/random_streams.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tagfleet::sim {
namespace {

TEST(RandomStreamsTest, SameSeedStreamAndIndexGiveTheSameSequence) {
  Rng a = MakeStream(7, "route", 2), b = MakeStream(7, "route", 2);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(RandomStreamsTest, StreamsDifferBySeedNameAndIndex) {
  const uint64_t base = StreamSeed(7, "route", 2);
  EXPECT_NE(base, StreamSeed(8, "route", 2));
  EXPECT_NE(base, StreamSeed(7, "rfid", 2));
  EXPECT_NE(base, StreamSeed(7, "route", 3));
  EXPECT_NE(StreamSeed(0, "a", 0), StreamSeed(0, "a", 1));
}

TEST(RandomStreamsTest, UniformAndNormalHaveTheirMoments) {
  Rng rng = MakeStream(1, "test");
  const int n = 20000;
  double sum_u = 0.0, sum_z = 0.0, sum_z2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = Uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum_u += u;
    const double z = StandardNormal(rng);
    sum_z += z;
    sum_z2 += z * z;
  }
  EXPECT_NEAR(sum_u / n, 0.5, 0.01);
  EXPECT_NEAR(sum_z / n, 0.0, 0.03);
  EXPECT_NEAR(sum_z2 / n, 1.0, 0.04);
}

TEST(RandomStreamsTest, UniformIndexStaysInRangeAndCoversIt) {
  Rng rng = MakeStream(3, "test");
  int hits[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) {
    const uint64_t k = UniformIndex(rng, 5);
    ASSERT_LT(k, 5u);
    ++hits[k];
  }
  for (const int h : hits) EXPECT_GT(h, 800);
}

}  // namespace
}  // namespace tagfleet::sim
