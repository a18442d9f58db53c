#include "common/token_bucket.h"

#include <gtest/gtest.h>

namespace tagfleet {
namespace {

using Clock = TokenBucket::Clock;
using std::chrono::milliseconds;

TEST(TokenBucketTest, StartsFullAndRefillsAtTheRateUpToTheBurst) {
  const Clock::time_point t0{};
  TokenBucket b(3.0, t0);
  EXPECT_TRUE(b.Take(1.0, 10.0, 3.0, t0));
  EXPECT_TRUE(b.Take(2.0, 10.0, 3.0, t0));
  EXPECT_FALSE(b.Take(1.0, 10.0, 3.0, t0));
  EXPECT_NEAR(b.WaitS(1.0, 10.0, 3.0), 0.1, 1e-12);
  EXPECT_FALSE(b.Take(1.0, 10.0, 3.0, t0 + milliseconds(50)));
  EXPECT_TRUE(b.Take(1.0, 10.0, 3.0, t0 + milliseconds(100)));
  // A long pause fills it to the burst, not beyond.
  EXPECT_TRUE(b.Take(0.0, 10.0, 3.0, t0 + milliseconds(100000)));
  EXPECT_DOUBLE_EQ(b.tokens(), 3.0);
}

TEST(TokenBucketTest, ACostAboveTheBurstPassesWhenFullAndLeavesDebt) {
  const Clock::time_point t0{};
  TokenBucket b(4.0, t0);
  EXPECT_TRUE(b.Take(10.0, 2.0, 4.0, t0));
  EXPECT_DOUBLE_EQ(b.tokens(), -6.0);
  // The debt is repaid at the rate: 6 tokens + 1 for the next take = 3.5 s at 2/s.
  EXPECT_FALSE(b.Take(1.0, 2.0, 4.0, t0 + milliseconds(3000)));
  EXPECT_TRUE(b.Take(1.0, 2.0, 4.0, t0 + milliseconds(3500)));
}

TEST(TokenBucketTest, ZeroRateNeverRefills) {
  const Clock::time_point t0{};
  TokenBucket b(1.0, t0);
  EXPECT_TRUE(b.Take(1.0, 0.0, 1.0, t0));
  EXPECT_FALSE(b.Take(1.0, 0.0, 1.0, t0 + milliseconds(100000)));
  EXPECT_DOUBLE_EQ(b.WaitS(1.0, 0.0, 1.0), 1.0);
}

}  // namespace
}  // namespace tagfleet
