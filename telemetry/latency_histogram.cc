#include "telemetry/latency_histogram.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace tagfleet::telemetry {
namespace {

constexpr std::array<double, 16> kDefaultBounds = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005,
                                                   0.01,   0.025,   0.05,   0.1,   0.25,   0.5,
                                                   1.0,    2.5,     5.0,    10.0};

}  // namespace

LatencyHistogram::LatencyHistogram(std::span<const double> upper_bounds_s)
    : bounds_(upper_bounds_s.begin(), upper_bounds_s.end()),
      counts_(new std::atomic<uint64_t>[upper_bounds_s.size() + 1]) {
  for (size_t i = 0; i < bounds_.size(); ++i) {
    if (!std::isfinite(bounds_[i]) || bounds_[i] <= 0.0 || (i > 0 && bounds_[i] <= bounds_[i - 1]))
      std::abort();
  }
  for (size_t i = 0; i <= bounds_.size(); ++i) counts_[i].store(0, std::memory_order_relaxed);
}

std::span<const double> LatencyHistogram::DefaultBounds() { return kDefaultBounds; }

void LatencyHistogram::Observe(double seconds) {
  // A clock that stepped back or a NaN counts as no time at all rather than poisoning the sum.
  if (!(seconds >= 0.0)) seconds = 0.0;
  const size_t bucket = static_cast<size_t>(
      std::lower_bound(bounds_.begin(), bounds_.end(), seconds) - bounds_.begin());
  counts_[bucket].fetch_add(1, std::memory_order_relaxed);
  const double ns = std::min(seconds * 1e9, 1e18);
  sum_ns_.fetch_add(static_cast<uint64_t>(std::llround(ns)), std::memory_order_relaxed);
}

HistogramSnapshot LatencyHistogram::Snapshot() const {
  HistogramSnapshot s;
  s.upper_bounds_s = bounds_;
  s.counts.resize(bounds_.size() + 1);
  for (size_t i = 0; i <= bounds_.size(); ++i) {
    s.counts[i] = counts_[i].load(std::memory_order_relaxed);
    s.count += s.counts[i];
  }
  s.sum_s = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) * 1e-9;
  return s;
}

}  // namespace tagfleet::telemetry
