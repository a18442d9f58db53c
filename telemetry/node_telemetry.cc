#include "telemetry/node_telemetry.h"

#include <fmt/format.h>

#include <array>
#include <cstdlib>

#include "telemetry/prometheus_text.h"
#include "transport/status_counters.h"

namespace tagfleet::telemetry {
namespace {

constexpr std::array kStates = {transport::NodeState::kStarting, transport::NodeState::kRunning,
                                transport::NodeState::kDegraded, transport::NodeState::kStopping};

MetricType TypeOf(transport::CounterKind kind) {
  return kind == transport::CounterKind::kGauge ? MetricType::kGauge : MetricType::kCounter;
}

}  // namespace

std::string RenderNodeMetrics(const transport::StatusMsg& status,
                              std::span<const NamedHistogram> histograms) {
  ExpositionWriter w;
  const std::array node_label = {Label{kNodeLabel, status.node}};
  for (const transport::CounterSpec& spec : transport::CountersOf(status.kind)) {
    const std::optional<uint64_t> value = transport::CounterValue(status, spec);
    if (!value) continue;
    w.Scalar(fmt::format("{}{}", kMetricPrefix, spec.name), TypeOf(spec.kind),
             fmt::format("{} ({})", spec.meaning, spec.unit), node_label, *value);
  }
  w.BeginFamily(kNodeStateMetric, MetricType::kGauge,
                "1 for the node's state in its latest heartbeat, 0 for the others");
  for (transport::NodeState state : kStates) {
    const std::array labels = {Label{kNodeLabel, status.node},
                               Label{kStateLabel, transport::NodeStateName(state)}};
    w.Sample("", labels, uint64_t{status.state == state ? 1u : 0u});
  }
  for (const NamedHistogram& h : histograms) {
    w.Histogram(fmt::format("{}{}", kMetricPrefix, h.spec.name), h.spec.meaning, node_label,
                h.histogram->Snapshot());
  }
  return w.text();
}

NodeTelemetry::NodeTelemetry(std::string node, transport::NodeKind kind) {
  auto initial = std::make_shared<transport::StatusMsg>();
  initial->node = std::move(node);
  initial->kind = kind;
  initial->state = transport::NodeState::kStarting;
  latest_ = std::move(initial);
  for (const HistogramSpec& spec : HistogramsOf(kind))
    histograms_.emplace_back(spec, std::make_unique<LatencyHistogram>());
}

void NodeTelemetry::Publish(const transport::StatusMsg& status) {
  std::shared_ptr<const transport::StatusMsg> previous =
      std::make_shared<const transport::StatusMsg>(status);
  {
    std::lock_guard<std::mutex> lock(mu_);
    latest_.swap(previous);
  }
  // `previous` is freed here, outside the lock, unless a handler still renders it.
}

std::shared_ptr<const transport::StatusMsg> NodeTelemetry::Latest() const {
  std::lock_guard<std::mutex> lock(mu_);
  return latest_;
}

LatencyHistogram& NodeTelemetry::Histogram(const HistogramSpec& spec) {
  for (auto& [s, h] : histograms_)
    if (s.name == spec.name) return *h;
  std::abort();
}

std::string NodeTelemetry::RenderMetrics() const {
  std::vector<NamedHistogram> histograms;
  histograms.reserve(histograms_.size());
  for (const auto& [spec, h] : histograms_) histograms.push_back({spec, h.get()});
  return RenderNodeMetrics(*Latest(), histograms);
}

}  // namespace tagfleet::telemetry
