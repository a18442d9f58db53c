#ifndef TAGFLEET_TELEMETRY_PROMETHEUS_TEXT_H_
#define TAGFLEET_TELEMETRY_PROMETHEUS_TEXT_H_

#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <string_view>

#include "telemetry/latency_histogram.h"

// The Prometheus text exposition format, version 0.0.4
// (https://prometheus.io/docs/instrumenting/exposition_formats/), written by hand: the nodes
// need a few counters, gauges and histograms, not a client library.
namespace tagfleet::telemetry {

inline constexpr std::string_view kExpositionContentType =
    "text/plain; version=0.0.4; charset=utf-8";

enum class MetricType { kCounter, kGauge, kHistogram };
std::string_view MetricTypeName(MetricType type);  // "counter", "gauge", "histogram"

struct Label {
  std::string_view name;
  std::string_view value;
};

// True for a valid metric name ([a-zA-Z_:][a-zA-Z0-9_:]*); label names are the same without ':'.
bool IsValidMetricName(std::string_view name);

// Appends metric families to one exposition text. Each family's samples follow its # HELP and
// # TYPE lines, which come once per family: starting a family twice, or with an invalid name, is
// a programmer error (abort), since a scraper refuses the whole text for it.
class ExpositionWriter {
 public:
  void BeginFamily(std::string_view name, MetricType type, std::string_view help);
  // A sample of the current family; `suffix` is "" or, for histograms, "_bucket"/"_sum"/"_count".
  void Sample(std::string_view suffix, std::span<const Label> labels, double value);
  void Sample(std::string_view suffix, std::span<const Label> labels, uint64_t value);

  // A family with one sample.
  void Scalar(std::string_view name, MetricType type, std::string_view help,
              std::span<const Label> labels, uint64_t value);
  // A histogram family: cumulative _bucket samples with `le` up to +Inf, then _sum and _count.
  void Histogram(std::string_view name, std::string_view help, std::span<const Label> labels,
                 const HistogramSnapshot& snapshot);

  const std::string& text() const { return text_; }

 private:
  void SampleText(std::string_view suffix, std::span<const Label> labels,
                  std::string_view extra_label, std::string_view extra_value,
                  std::string_view value);

  std::string text_;
  std::string family_;
  std::set<std::string, std::less<>> families_;
};

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_PROMETHEUS_TEXT_H_
