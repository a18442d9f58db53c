#ifndef TAGFLEET_TELEMETRY_HISTOGRAM_SPECS_H_
#define TAGFLEET_TELEMETRY_HISTOGRAM_SPECS_H_

#include <span>
#include <string_view>

#include "transport/messages.h"

// The latency histograms of the nodes as one table, like the heartbeat counters of
// transport/status_counters.h: each histogram's metric name (without the tagfleet_ prefix) and
// what it times. Histograms are served on /metrics only; the heartbeat carries no buckets.
namespace tagfleet::telemetry {

struct HistogramSpec {
  std::string_view name;  // [a-z_]+, ends in _seconds.
  std::string_view meaning;
};

namespace histograms {

// tagfleet-mapper
inline constexpr HistogramSpec kDetectionSeconds{
    "detection_seconds", "loop-closure detection of one applied inquiry (candidates, similarity)"};
inline constexpr HistogramSpec kOptimizerRoundSeconds{
    "optimizer_round_seconds",
    "one background optimisation round: graph copy, solve and write-back"};

// tagfleet-inventory
inline constexpr HistogramSpec kQuerySeconds{
    "query_seconds", "answering one request: the query on the tag store and the reply's write"};

}  // namespace histograms

// The histograms a node kind serves, in the order /metrics lists them.
std::span<const HistogramSpec> HistogramsOf(transport::NodeKind kind);

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_HISTOGRAM_SPECS_H_
