#include "telemetry/latency_histogram.h"

#include <gtest/gtest.h>

#include <array>
#include <thread>
#include <vector>

namespace tagfleet::telemetry {
namespace {

TEST(LatencyHistogramTest, CountsEachObservationInTheFirstBucketThatHoldsIt) {
  const std::array<double, 3> bounds = {0.001, 0.01, 0.1};
  LatencyHistogram h(bounds);
  h.Observe(0.0005);
  h.Observe(0.001);  // On the bound: Prometheus buckets are "less or equal".
  h.Observe(0.05);
  h.Observe(3.0);   // Beyond the last bound: +Inf.
  h.Observe(-1.0);  // A clock step back counts as zero time.
  const HistogramSnapshot s = h.Snapshot();
  EXPECT_EQ(s.upper_bounds_s, std::vector<double>(bounds.begin(), bounds.end()));
  EXPECT_EQ(s.counts, (std::vector<uint64_t>{3, 0, 1, 1}));
  EXPECT_EQ(s.count, 5u);
  EXPECT_NEAR(s.sum_s, 0.0005 + 0.001 + 0.05 + 3.0, 1e-9);
}

TEST(LatencyHistogramTest, DefaultBoundsAscendFrom100UsTo10S) {
  const std::span<const double> b = LatencyHistogram::DefaultBounds();
  ASSERT_FALSE(b.empty());
  EXPECT_DOUBLE_EQ(b.front(), 0.0001);
  EXPECT_DOUBLE_EQ(b.back(), 10.0);
  for (size_t i = 1; i < b.size(); ++i) EXPECT_LT(b[i - 1], b[i]);
}

TEST(LatencyHistogramTest, ObservationsFromManyThreadsAreAllCounted) {
  LatencyHistogram h;
  constexpr int kThreads = 4, kEach = 20000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&h, t] {
      for (int i = 0; i < kEach; ++i) h.Observe(0.001 * (t + 1));
    });
  }
  // Reading while they observe: the count is always the sum of the buckets read.
  for (int i = 0; i < 100; ++i) {
    const HistogramSnapshot s = h.Snapshot();
    uint64_t sum = 0;
    for (uint64_t c : s.counts) sum += c;
    EXPECT_EQ(sum, s.count);
  }
  for (std::thread& t : threads) t.join();
  const HistogramSnapshot s = h.Snapshot();
  EXPECT_EQ(s.count, uint64_t{kThreads} * kEach);
  EXPECT_NEAR(s.sum_s, kEach * 0.001 * (1 + 2 + 3 + 4), 1e-6);
}

}  // namespace
}  // namespace tagfleet::telemetry
