#ifndef TAGFLEET_TELEMETRY_NODE_TELEMETRY_H_
#define TAGFLEET_TELEMETRY_NODE_TELEMETRY_H_

#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "telemetry/histogram_specs.h"
#include "telemetry/latency_histogram.h"
#include "transport/messages.h"

namespace tagfleet::telemetry {

// The metric family names that are not heartbeat counters or histograms.
inline constexpr std::string_view kMetricPrefix = "tagfleet_";
inline constexpr std::string_view kNodeStateMetric = "tagfleet_node_state";
inline constexpr std::string_view kNodeLabel = "node";
inline constexpr std::string_view kStateLabel = "state";

struct NamedHistogram {
  HistogramSpec spec;
  const LatencyHistogram* histogram = nullptr;
};

// The Prometheus text of one node: its heartbeat's counters (read through the typed table of
// transport/status_counters.h, in its order; a counter the heartbeat lacks is left out), the
// node's state as a gauge per state and the histograms, each sample labelled node="<name>".
std::string RenderNodeMetrics(const transport::StatusMsg& status,
                              std::span<const NamedHistogram> histograms);

// What a node shows its HTTP front end: the heartbeat it last published on tagfleet/status and
// its latency histograms. The node's loop hands each heartbeat over with Publish (one copy under
// a mutex); the HTTP worker threads read the latest without ever waiting on the loop.
class NodeTelemetry {
 public:
  // Until the first Publish the state is STARTING with no counters. The histograms are those of
  // HistogramsOf(kind), created here, so that none is added while handlers read them.
  NodeTelemetry(std::string node, transport::NodeKind kind);
  NodeTelemetry(const NodeTelemetry&) = delete;
  NodeTelemetry& operator=(const NodeTelemetry&) = delete;

  void Publish(const transport::StatusMsg& status);
  std::shared_ptr<const transport::StatusMsg> Latest() const;

  // The node's histogram of `spec`; a spec outside HistogramsOf(kind) is a programmer error.
  LatencyHistogram& Histogram(const HistogramSpec& spec);

  std::string RenderMetrics() const;

 private:
  mutable std::mutex mu_;
  std::shared_ptr<const transport::StatusMsg> latest_;
  std::vector<std::pair<HistogramSpec, std::unique_ptr<LatencyHistogram>>> histograms_;
};

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_NODE_TELEMETRY_H_
