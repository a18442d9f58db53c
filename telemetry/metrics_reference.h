#ifndef TAGFLEET_TELEMETRY_METRICS_REFERENCE_H_
#define TAGFLEET_TELEMETRY_METRICS_REFERENCE_H_

#include <string>
#include <string_view>

namespace tagfleet::telemetry {

// The lines of docs/metrics.md between these markers are MetricsReferenceMarkdown(), generated
// from the counter table (transport/status_counters.h) and the histogram table
// (histogram_specs.h); metrics_reference_test.cc fails when they differ.
inline constexpr std::string_view kReferenceBegin = "<!-- metrics-reference:begin -->";
inline constexpr std::string_view kReferenceEnd = "<!-- metrics-reference:end -->";

// One Markdown table per node kind: every metric family its /metrics serves, with type, labels,
// meaning and unit.
std::string MetricsReferenceMarkdown();

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_METRICS_REFERENCE_H_
