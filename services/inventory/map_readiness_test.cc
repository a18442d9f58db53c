#include "services/inventory/map_readiness.h"

#include <gtest/gtest.h>

namespace tagfleet::inventory {
namespace {

using std::chrono::milliseconds;
using Clock = MapReadiness::Clock;

TEST(MapReadinessTest, ReadyOnceTheStreamWasQuietForTheSettleTime) {
  MapReadiness r({.settle = milliseconds(500), .max_wait = milliseconds(10000)});
  const Clock::time_point t0{};
  EXPECT_FALSE(r.Ready(t0 + milliseconds(60000)));  // Nothing received: never ready.
  r.OnSamples(t0);
  r.OnSamples(t0 + milliseconds(120));  // The history in bursts, 120 ms apart.
  EXPECT_FALSE(r.Ready(t0 + milliseconds(400)));
  r.OnSamples(t0 + milliseconds(450));
  EXPECT_FALSE(r.Ready(t0 + milliseconds(949)));
  EXPECT_TRUE(r.Ready(t0 + milliseconds(950)));
  r.OnSamples(t0 + milliseconds(960));  // Latched: updates do not take readiness back.
  EXPECT_TRUE(r.Ready(t0 + milliseconds(961)));
}

TEST(MapReadinessTest, AStreamThatNeverPausesIsReadyAfterTheMaximumWait) {
  MapReadiness r({.settle = milliseconds(500), .max_wait = milliseconds(3000)});
  const Clock::time_point t0 = Clock::time_point{} + milliseconds(777);
  bool ready = false;
  int ms = 0;
  for (; ms <= 5000 && !ready; ms += 10) {
    r.OnSamples(t0 + milliseconds(ms));
    ready = r.Ready(t0 + milliseconds(ms));
  }
  EXPECT_TRUE(ready);
  EXPECT_EQ(ms, 3010);  // Checked right after the sample at 3000 ms.
}

TEST(MapReadinessTest, ZeroSettleIsReadyAtTheFirstSample) {
  MapReadiness r({.settle = milliseconds(0), .max_wait = milliseconds(3000)});
  const Clock::time_point t0{};
  EXPECT_FALSE(r.Ready(t0));
  r.OnSamples(t0);
  EXPECT_TRUE(r.Ready(t0));
}

}  // namespace
}  // namespace tagfleet::inventory
