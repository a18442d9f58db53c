#include "transport/instance_tracker.h"

#include <gtest/gtest.h>

namespace tagfleet::transport {
namespace {

TEST(InstanceTrackerTest, CountsOpenInstancesPerParticipant) {
  InstanceTracker t(100);
  t.Opened(1, 7);
  t.Opened(2, 7);
  t.Opened(2, 7);  // The same instance again: still one.
  t.Opened(3, 8);
  EXPECT_EQ(t.open(7), 2u);
  EXPECT_EQ(t.open(8), 1u);
  EXPECT_EQ(t.open(9), 0u);
  EXPECT_EQ(t.total(), 3u);
  t.Closed(1);
  t.Closed(1);   // Twice: no underflow.
  t.Closed(42);  // Never seen.
  EXPECT_EQ(t.open(7), 1u);
  t.Closed(2);
  EXPECT_EQ(t.open(7), 0u);
  EXPECT_EQ(t.total(), 1u);
}

TEST(InstanceTrackerTest, ForgetsEverythingPastItsBound) {
  InstanceTracker t(2);
  t.Opened(1, 7);
  t.Opened(2, 7);
  t.Opened(3, 8);
  EXPECT_EQ(t.total(), 1u);
  EXPECT_EQ(t.open(7), 0u);
  EXPECT_EQ(t.open(8), 1u);
}

}  // namespace
}  // namespace tagfleet::transport
