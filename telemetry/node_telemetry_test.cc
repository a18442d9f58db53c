#include "telemetry/node_telemetry.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "telemetry/exposition_test_util.h"
#include "transport/status_counters.h"

namespace tagfleet::telemetry {
namespace {

using testing::FindSample;
using testing::ParseExposition;
namespace counters = transport::counters;

// A heartbeat with every counter of `kind`, each with a value of its own.
transport::StatusMsg FullHeartbeat(transport::NodeKind kind, const std::string& node) {
  transport::StatusMsg msg;
  msg.node = node;
  msg.kind = kind;
  msg.state = transport::NodeState::kRunning;
  msg.stamp_s = 1.0e9;
  uint64_t v = 1;
  for (const transport::CounterSpec& c : transport::CountersOf(kind)) AddCounter(msg, c, v++);
  return msg;
}

TEST(NodeTelemetryTest, EveryCounterOfEveryNodeKindRendersWithItsTypeAndHelp) {
  for (transport::NodeKind kind : transport::CountingNodeKinds()) {
    NodeTelemetry telemetry("node-1", kind);
    telemetry.Publish(FullHeartbeat(kind, "node-1"));
    const auto parsed = ParseExposition(telemetry.RenderMetrics());
    uint64_t v = 1;
    for (const transport::CounterSpec& c : transport::CountersOf(kind)) {
      const std::string name = "tagfleet_" + std::string(c.name);
      ASSERT_TRUE(parsed.type.count(name)) << name;
      EXPECT_EQ(parsed.type.at(name),
                c.kind == transport::CounterKind::kGauge ? "gauge" : "counter");
      EXPECT_EQ(parsed.help.at(name), std::string(c.meaning) + " (" + std::string(c.unit) + ")");
      const auto* s = FindSample(parsed, name, {{"node", "node-1"}});
      ASSERT_NE(s, nullptr) << name;
      EXPECT_EQ(s->value, static_cast<double>(v++));
    }
    for (const HistogramSpec& h : HistogramsOf(kind)) {
      const std::string name = "tagfleet_" + std::string(h.name);
      EXPECT_EQ(parsed.type.at(name), "histogram");
      EXPECT_NE(FindSample(parsed, name + "_count", {{"node", "node-1"}}), nullptr);
    }
  }
}

TEST(NodeTelemetryTest, TheStateIsOneGaugePerStateAndStartingUntilTheFirstHeartbeat) {
  NodeTelemetry telemetry("agent-r1", transport::NodeKind::kAgent);
  auto parsed = ParseExposition(telemetry.RenderMetrics());
  EXPECT_EQ(FindSample(parsed, "tagfleet_node_state", {{"state", "STARTING"}})->value, 1.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_node_state", {{"state", "RUNNING"}})->value, 0.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_acked_seq"), nullptr) << "no heartbeat, no counters";
  transport::StatusMsg msg = FullHeartbeat(transport::NodeKind::kAgent, "agent-r1");
  msg.state = transport::NodeState::kDegraded;
  telemetry.Publish(msg);
  parsed = ParseExposition(telemetry.RenderMetrics());
  EXPECT_EQ(FindSample(parsed, "tagfleet_node_state", {{"state", "DEGRADED"}})->value, 1.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_node_state", {{"state", "STARTING"}})->value, 0.0);
  EXPECT_EQ(telemetry.Latest()->state, transport::NodeState::kDegraded);
}

TEST(NodeTelemetryTest, CountersTheHeartbeatLacksAndUnknownNamesAreLeftOut) {
  transport::StatusMsg msg;
  msg.node = "mapper";
  msg.kind = transport::NodeKind::kMapper;
  AddCounter(msg, counters::kNodes, 7);
  msg.counters.emplace_back("not_a_counter", 5);
  const auto parsed = ParseExposition(RenderNodeMetrics(msg, {}));
  EXPECT_EQ(FindSample(parsed, "tagfleet_nodes")->value, 7.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_not_a_counter"), nullptr);
  EXPECT_EQ(FindSample(parsed, "tagfleet_loop_closures"), nullptr);
}

TEST(NodeTelemetryTest, HistogramsAreTheNodeKindsAndRenderWhatWasObserved) {
  NodeTelemetry telemetry("mapper", transport::NodeKind::kMapper);
  telemetry.Histogram(histograms::kDetectionSeconds).Observe(0.002);
  telemetry.Histogram(histograms::kDetectionSeconds).Observe(0.004);
  telemetry.Histogram(histograms::kOptimizerRoundSeconds).Observe(0.3);
  const auto parsed = ParseExposition(telemetry.RenderMetrics());
  EXPECT_EQ(FindSample(parsed, "tagfleet_detection_seconds_count")->value, 2.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_detection_seconds_bucket", {{"le", "0.0025"}})->value,
            1.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_optimizer_round_seconds_count")->value, 1.0);
  EXPECT_EQ(FindSample(parsed, "tagfleet_query_seconds_count"), nullptr);
}

TEST(NodeTelemetryDeathTest, AHistogramOfAnotherNodeKindIsAProgrammerError) {
  NodeTelemetry telemetry("agent-r1", transport::NodeKind::kAgent);
  EXPECT_DEATH(telemetry.Histogram(histograms::kQuerySeconds), "");
}

TEST(NodeTelemetryTest, MetricFamilyNamesAreUniquePerNodeKind) {
  for (transport::NodeKind kind : transport::CountingNodeKinds()) {
    std::set<std::string> names = {std::string(kNodeStateMetric)};
    for (const transport::CounterSpec& c : transport::CountersOf(kind))
      EXPECT_TRUE(names.insert("tagfleet_" + std::string(c.name)).second) << c.name;
    for (const HistogramSpec& h : HistogramsOf(kind)) {
      for (const char* suffix : {"", "_bucket", "_sum", "_count"})
        EXPECT_TRUE(names.insert("tagfleet_" + std::string(h.name) + suffix).second) << h.name;
    }
  }
}

}  // namespace
}  // namespace tagfleet::telemetry
