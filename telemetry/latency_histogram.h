#ifndef TAGFLEET_TELEMETRY_LATENCY_HISTOGRAM_H_
#define TAGFLEET_TELEMETRY_LATENCY_HISTOGRAM_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace tagfleet::telemetry {

// What a histogram held at one moment. `counts` has one entry per bucket of `upper_bounds_s`
// plus the last, unbounded one (+Inf); each counts only its own bucket, not the ones below.
struct HistogramSnapshot {
  std::vector<double> upper_bounds_s;
  std::vector<uint64_t> counts;
  double sum_s = 0.0;
  uint64_t count = 0;  // The sum of `counts`.
};

// A latency histogram with fixed buckets, cheap to observe from hot paths (a few relaxed atomic
// increments, no lock, no allocation) and safe to observe and read from any threads at once.
class LatencyHistogram {
 public:
  // Ascending, finite, positive upper bounds in seconds (a programmer error otherwise).
  explicit LatencyHistogram(std::span<const double> upper_bounds_s = DefaultBounds());
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  // 100 us to 10 s, about three buckets per decade: an inquiry's detection, an optimiser round
  // and a query all fall inside.
  static std::span<const double> DefaultBounds();

  void Observe(double seconds);
  void ObserveSince(std::chrono::steady_clock::time_point start) {
    Observe(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  // Buckets are read one by one while others may observe, so `count` is always the sum of the
  // buckets read; `sum_s` may lag or lead them by the observations in flight.
  HistogramSnapshot Snapshot() const;

 private:
  std::vector<double> bounds_;
  std::unique_ptr<std::atomic<uint64_t>[]> counts_;  // bounds_.size() + 1
  std::atomic<uint64_t> sum_ns_{0};
};

}  // namespace tagfleet::telemetry

#endif  // TAGFLEET_TELEMETRY_LATENCY_HISTOGRAM_H_
