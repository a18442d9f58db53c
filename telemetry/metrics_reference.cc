#include "telemetry/metrics_reference.h"

#include <fmt/format.h>

#include "telemetry/histogram_specs.h"
#include "telemetry/node_telemetry.h"
#include "transport/status_counters.h"

namespace tagfleet::telemetry {

std::string MetricsReferenceMarkdown() {
  std::string out;
  for (transport::NodeKind kind : transport::CountingNodeKinds()) {
    out += fmt::format("\n### tagfleet-{}\n\n", transport::NodeKindName(kind));
    out += "| metric | type | labels | meaning | unit |\n|---|---|---|---|---|\n";
    for (const transport::CounterSpec& c : transport::CountersOf(kind)) {
      out += fmt::format("| `{}{}` | {} | `{}` | {} | {} |\n", kMetricPrefix, c.name,
                         c.kind == transport::CounterKind::kGauge ? "gauge" : "counter", kNodeLabel,
                         c.meaning, c.unit);
    }
    out += fmt::format(
        "| `{}` | gauge | `{}`, `{}` | 1 for the node's state in its latest heartbeat "
        "(STARTING, RUNNING, DEGRADED, STOPPING), 0 for the others | flag |\n",
        kNodeStateMetric, kNodeLabel, kStateLabel);
    for (const HistogramSpec& h : HistogramsOf(kind)) {
      out += fmt::format("| `{}{}` | histogram | `{}`, `le` | {} | s |\n", kMetricPrefix, h.name,
                         kNodeLabel, h.meaning);
    }
  }
  return out;
}

}  // namespace tagfleet::telemetry
