#include "transport/rate_limited_log.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <chrono>

namespace tagfleet::transport {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// Lines as logged, without the sink's line ending.
std::vector<std::string> Lines(spdlog::sinks::ringbuffer_sink_mt& sink) {
  std::vector<std::string> lines = sink.last_formatted();
  for (std::string& line : lines) {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  }
  return lines;
}

TEST(RateLimiterTest, OneLinePerKeyPerIntervalWithSuppressedCount) {
  RateLimiter limiter(seconds(1));
  const RateLimiter::Clock::time_point t0{};
  uint64_t suppressed = 99;
  EXPECT_TRUE(limiter.Allow(1, t0, &suppressed));
  EXPECT_EQ(suppressed, 0u);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(limiter.Allow(1, t0 + milliseconds(100 * i)));
  // Another key has its own budget.
  EXPECT_TRUE(limiter.Allow(2, t0 + milliseconds(500)));
  EXPECT_FALSE(limiter.Allow(1, t0 + milliseconds(999)));
  EXPECT_TRUE(limiter.Allow(1, t0 + milliseconds(1000), &suppressed));
  EXPECT_EQ(suppressed, 6u);
  EXPECT_TRUE(limiter.Allow(1, t0 + milliseconds(2500), &suppressed));
  EXPECT_EQ(suppressed, 0u);
}

TEST(RateLimitedLogTest, SuppressesFloodAndReportsCount) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(100);
  auto logger = std::make_shared<spdlog::logger>("rate_limited_log_test", sink);
  logger->set_pattern("%v");
  // An interval far longer than the test, so the outcome does not depend on timing.
  RateLimitedLog log(std::chrono::hours(1), logger);
  for (int i = 0; i < 1000; ++i) log.Log(7, spdlog::level::warn, "bad sample {}", i);
  log.Log(8, spdlog::level::warn, "other reason");
  const std::vector<std::string> lines = Lines(*sink);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("bad sample 0", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("other reason", 0), 0u) << lines[1];
}

TEST(RateLimitedLogTest, NextLineCarriesSuppressedCount) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(100);
  auto logger = std::make_shared<spdlog::logger>("rate_limited_log_test2", sink);
  logger->set_pattern("%v");
  RateLimitedLog log(seconds(1), logger);
  const RateLimiter::Clock::time_point t0{};
  log.LogAt(t0, 1, spdlog::level::warn, "first");
  log.LogAt(t0 + milliseconds(10), 1, spdlog::level::warn, "held back");
  log.LogAt(t0 + milliseconds(20), 1, spdlog::level::warn, "held back");
  log.LogAt(t0 + milliseconds(1500), 1, spdlog::level::warn, "later {}", 42);
  const std::vector<std::string> lines = Lines(*sink);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "first");
  EXPECT_EQ(lines[1], "later 42 [2 similar lines suppressed]");
}

TEST(RateLimitedLogTest, LevelBelowLoggerThresholdIsNotCounted) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(10);
  auto logger = std::make_shared<spdlog::logger>("rate_limited_log_test3", sink);
  logger->set_level(spdlog::level::info);
  RateLimitedLog log(std::chrono::hours(1), logger);
  log.Log(1, spdlog::level::debug, "invisible");
  log.Log(1, spdlog::level::info, "visible");
  EXPECT_EQ(Lines(*sink).size(), 1u);
}

}  // namespace
}  // namespace tagfleet::transport
