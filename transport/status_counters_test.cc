#include "transport/status_counters.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "common/identifier.h"

namespace tagfleet::transport {
namespace {

TEST(StatusCountersTest, EveryCounterIsAValidUniqueNameWithMeaningAndUnit) {
  for (NodeKind kind : {NodeKind::kMapper, NodeKind::kAgent, NodeKind::kInventory}) {
    std::set<std::string_view> names;
    for (const CounterSpec& c : CountersOf(kind)) {
      EXPECT_TRUE(IsValidId(c.name, IdKind::kCounter)) << c.name;
      EXPECT_TRUE(names.insert(c.name).second) << "twice: " << c.name;
      EXPECT_FALSE(c.meaning.empty()) << c.name;
      EXPECT_FALSE(c.unit.empty()) << c.name;
      EXPECT_EQ(FindCounter(kind, c.name), &c);
    }
    EXPECT_FALSE(names.empty());
  }
  EXPECT_EQ(FindCounter(NodeKind::kMapper, "loop_closure"), nullptr) << "a typo is no counter";
}

TEST(StatusCountersTest, LevelsAreGaugesTotalsCounters) {
  EXPECT_EQ(counters::kHeldNow.kind, CounterKind::kGauge);
  EXPECT_EQ(counters::kRobots.kind, CounterKind::kGauge);
  EXPECT_EQ(counters::kNodes.kind, CounterKind::kGauge);
  EXPECT_EQ(counters::kConnected.kind, CounterKind::kGauge);
  EXPECT_EQ(counters::kSnapshotAgeS.kind, CounterKind::kGauge);
  EXPECT_EQ(counters::kInquiriesReceived.kind, CounterKind::kCounter);
  EXPECT_EQ(counters::kResends.kind, CounterKind::kCounter);
  EXPECT_EQ(counters::kQueriesWhere.kind, CounterKind::kCounter);
  const CounterSpec* rejected = FindCounter(NodeKind::kMapper, "rejected_bad_id");
  ASSERT_NE(rejected, nullptr);
  EXPECT_EQ(rejected->kind, CounterKind::kCounter);
}

TEST(StatusCountersTest, EveryCounterTheMapperPublishesIsInItsTable) {
  // The closure guard's two counters were once published without a table entry.
  EXPECT_NE(FindCounter(NodeKind::kMapper, counters::kClosuresInconsistent.name), nullptr);
  EXPECT_NE(FindCounter(NodeKind::kMapper, counters::kClosuresDropped.name), nullptr);
}

TEST(StatusCountersTest, StateAndKindNamesAreTheWiresWithoutPrefix) {
  EXPECT_EQ(NodeStateName(NodeState::kStarting), "STARTING");
  EXPECT_EQ(NodeStateName(NodeState::kRunning), "RUNNING");
  EXPECT_EQ(NodeStateName(NodeState::kDegraded), "DEGRADED");
  EXPECT_EQ(NodeStateName(NodeState::kStopping), "STOPPING");
  EXPECT_EQ(NodeKindName(NodeKind::kMapper), "mapper");
  EXPECT_EQ(NodeKindName(NodeKind::kAgent), "agent");
  EXPECT_EQ(NodeKindName(NodeKind::kInventory), "inventory");
  EXPECT_EQ(CountingNodeKinds().size(), 3u);
}

TEST(StatusCountersTest, OneRejectedCounterPerReasonNamedAfterIt) {
  for (size_t r = 0; r < kNumRejectReasons; ++r) {
    const auto reason = static_cast<RejectReason>(r);
    const std::string name = std::string("rejected_") + RejectReasonName(reason);
    EXPECT_EQ(RejectedCounterName(reason), name);
    EXPECT_NE(FindCounter(NodeKind::kMapper, name), nullptr) << name;
  }
}

TEST(StatusCountersTest, PublishedCountersReadBackThroughTheSameDefinition) {
  StatusMsg msg;
  AddCounter(msg, counters::kLoopClosures, 12);
  AddCounter(msg, counters::kFrames, 1);
  EXPECT_EQ(CounterValue(msg, counters::kLoopClosures), 12u);
  EXPECT_EQ(CounterValue(msg, counters::kFrames), 1u);
  EXPECT_EQ(CounterValue(msg, counters::kNodes), std::nullopt);
  ASSERT_EQ(msg.counters.size(), 2u);
  EXPECT_EQ(msg.counters[0].first, "loop_closures");
}

}  // namespace
}  // namespace tagfleet::transport
