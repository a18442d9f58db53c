#include "telemetry/prometheus_text.h"

#include <gtest/gtest.h>

#include <array>

#include "telemetry/exposition_test_util.h"

namespace tagfleet::telemetry {
namespace {

using testing::FindSample;
using testing::ParseExposition;

TEST(PrometheusTextTest, WritesHelpTypeAndSamplesWithEscapedLabels) {
  ExpositionWriter w;
  const std::array labels = {Label{"node", "map\"per\\1\nx"}};
  w.Scalar("tagfleet_inquiries_received", MetricType::kCounter, "inquiries\\received\nin total",
           labels, 42);
  w.Scalar("tagfleet_held_now", MetricType::kGauge, "held", labels, 3);
  EXPECT_EQ(w.text(),
            "# HELP tagfleet_inquiries_received inquiries\\\\received\\nin total\n"
            "# TYPE tagfleet_inquiries_received counter\n"
            "tagfleet_inquiries_received{node=\"map\\\"per\\\\1\\nx\"} 42\n"
            "# HELP tagfleet_held_now held\n"
            "# TYPE tagfleet_held_now gauge\n"
            "tagfleet_held_now{node=\"map\\\"per\\\\1\\nx\"} 3\n");
  const auto parsed = ParseExposition(w.text());
  const auto* s = FindSample(parsed, "tagfleet_inquiries_received");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->labels.at("node"), "map\"per\\1\nx");
  EXPECT_EQ(s->value, 42.0);
  EXPECT_EQ(parsed.type.at("tagfleet_held_now"), "gauge");
}

TEST(PrometheusTextTest, HistogramBucketsAreCumulativeUpToInfThenSumAndCount) {
  const std::array<double, 3> bounds = {0.001, 0.01, 0.1};
  LatencyHistogram h(bounds);
  for (double v : {0.0005, 0.002, 0.003, 0.05, 7.0}) h.Observe(v);
  ExpositionWriter w;
  const std::array labels = {Label{"node", "mapper"}};
  w.Histogram("tagfleet_detection_seconds", "detection", labels, h.Snapshot());
  const auto parsed = ParseExposition(w.text());
  EXPECT_EQ(parsed.type.at("tagfleet_detection_seconds"), "histogram");
  std::vector<std::pair<std::string, double>> buckets;
  for (const auto& s : parsed.samples)
    if (s.name == "tagfleet_detection_seconds_bucket")
      buckets.emplace_back(s.labels.at("le"), s.value);
  EXPECT_EQ(buckets, (std::vector<std::pair<std::string, double>>{
                         {"0.001", 1}, {"0.01", 3}, {"0.1", 4}, {"+Inf", 5}}));
  const auto* count = FindSample(parsed, "tagfleet_detection_seconds_count");
  const auto* sum = FindSample(parsed, "tagfleet_detection_seconds_sum");
  ASSERT_NE(count, nullptr);
  ASSERT_NE(sum, nullptr);
  EXPECT_EQ(count->value, 5.0);
  EXPECT_NEAR(sum->value, 0.0005 + 0.002 + 0.003 + 0.05 + 7.0, 1e-9);
  // _sum and _count come after every bucket.
  EXPECT_LT(w.text().find("le=\"+Inf\""), w.text().find("_sum"));
  EXPECT_LT(w.text().find("_sum"), w.text().find("_count"));
}

TEST(PrometheusTextTest, MetricNames) {
  EXPECT_TRUE(IsValidMetricName("tagfleet_held_now"));
  EXPECT_TRUE(IsValidMetricName("a:b_c1"));
  EXPECT_FALSE(IsValidMetricName(""));
  EXPECT_FALSE(IsValidMetricName("1abc"));
  EXPECT_FALSE(IsValidMetricName("tagfleet.held"));
  EXPECT_FALSE(IsValidMetricName("tagfleet-held"));
}

TEST(PrometheusTextDeathTest, AFamilyTwiceIsAProgrammerError) {
  ExpositionWriter w;
  w.Scalar("x", MetricType::kGauge, "x", {}, 1);
  EXPECT_DEATH(w.Scalar("x", MetricType::kGauge, "x", {}, 2), "");
}

}  // namespace
}  // namespace tagfleet::telemetry
