#ifndef TAGFLEET_TRANSPORT_RATE_LIMITED_LOG_H_
#define TAGFLEET_TRANSPORT_RATE_LIMITED_LOG_H_

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <utility>

namespace tagfleet::transport {

// Lets through at most one line per key per interval and counts the rest, so that a flood of
// bad samples costs a counter increment each instead of a log line each.
class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RateLimiter(Clock::duration interval) : interval_(interval) {}

  // True if a line for `key` may be written at `now`. Then *suppressed (if given) is the number
  // of lines for `key` held back since the last one that was let through.
  bool Allow(uint64_t key, Clock::time_point now, uint64_t* suppressed = nullptr) {
    std::lock_guard<std::mutex> lock(mu_);
    Entry& e = entries_[key];
    if (e.ever && now - e.last < interval_) {
      ++e.suppressed;
      return false;
    }
    if (suppressed != nullptr) *suppressed = e.suppressed;
    e = Entry{.ever = true, .last = now, .suppressed = 0};
    return true;
  }

 private:
  struct Entry {
    bool ever = false;
    Clock::time_point last{};
    uint64_t suppressed = 0;
  };
  const Clock::duration interval_;
  std::mutex mu_;
  std::unordered_map<uint64_t, Entry> entries_;
};

// spdlog behind a RateLimiter. The line that gets through says how many were suppressed.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::steady_clock::duration interval = std::chrono::seconds(1),
                          std::shared_ptr<spdlog::logger> logger = nullptr)
      : limiter_(interval), logger_(std::move(logger)) {}

  template <typename... Args>
  void Log(uint64_t key, spdlog::level::level_enum level, fmt::format_string<Args...> format,
           Args&&... args) {
    LogAt(RateLimiter::Clock::now(), key, level, format, std::forward<Args>(args)...);
  }

  // Log with an explicit time, for callers that already have one (and for tests).
  template <typename... Args>
  void LogAt(RateLimiter::Clock::time_point now, uint64_t key, spdlog::level::level_enum level,
             fmt::format_string<Args...> format, Args&&... args) {
    spdlog::logger* logger = logger_ ? logger_.get() : spdlog::default_logger_raw();
    // Lines the logger would discard anyway neither use up the budget nor count as suppressed.
    if (!logger->should_log(level)) return;
    uint64_t suppressed = 0;
    if (!limiter_.Allow(key, now, &suppressed)) return;
    std::string line = fmt::format(format, std::forward<Args>(args)...);
    if (suppressed > 0) {
      logger->log(level, "{} [{} similar lines suppressed]", line, suppressed);
    } else {
      logger->log(level, "{}", line);
    }
  }

 private:
  RateLimiter limiter_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_RATE_LIMITED_LOG_H_
