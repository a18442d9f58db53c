#include "http/rate_limiter.h"

#include <gtest/gtest.h>

#include <string>

namespace tagfleet::http {
namespace {

using Clock = RateLimiter::Clock;
using std::chrono::milliseconds;

TEST(RateLimiterTest, BurstThenSustainedRatePerKey) {
  RateLimiter limiter({.rate_per_s = 10.0, .burst = 5.0, .max_keys = 16});
  const Clock::time_point t0{};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.Allow("a", t0)) << i;
  double retry_s = 0.0;
  EXPECT_FALSE(limiter.Allow("a", t0, &retry_s));
  EXPECT_NEAR(retry_s, 0.1, 1e-9);
  // Another address is not affected by the first one's flood.
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.Allow("b", t0)) << i;
  // 10 per second: one more token every 100 ms.
  EXPECT_FALSE(limiter.Allow("a", t0 + milliseconds(50)));
  EXPECT_TRUE(limiter.Allow("a", t0 + milliseconds(100)));
  EXPECT_FALSE(limiter.Allow("a", t0 + milliseconds(100)));
  // A pause refills up to the burst, not beyond.
  const Clock::time_point later = t0 + milliseconds(60000);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.Allow("a", later)) << i;
  EXPECT_FALSE(limiter.Allow("a", later));
  EXPECT_EQ(limiter.refused(), 4u);
}

TEST(RateLimiterTest, TracksABoundedNumberOfKeysForgettingTheLongestUnseen) {
  RateLimiter limiter({.rate_per_s = 1.0, .burst = 1.0, .max_keys = 3});
  const Clock::time_point t0{};
  EXPECT_TRUE(limiter.Allow("a", t0));
  EXPECT_TRUE(limiter.Allow("b", t0));
  EXPECT_TRUE(limiter.Allow("c", t0));
  EXPECT_FALSE(limiter.Allow("a", t0));  // "a" is now the most recently seen.
  EXPECT_TRUE(limiter.Allow("d", t0));   // Forgets "b".
  EXPECT_EQ(limiter.tracked(), 3u);
  EXPECT_FALSE(limiter.Allow("a", t0));  // Still tracked: still empty.
  EXPECT_FALSE(limiter.Allow("d", t0));
  EXPECT_TRUE(limiter.Allow("b", t0));  // Forgotten: starts again with a full bucket.
  for (int i = 0; i < 10000; ++i) limiter.Allow("k" + std::to_string(i), t0);
  EXPECT_EQ(limiter.tracked(), 3u);
}

}  // namespace
}  // namespace tagfleet::http
