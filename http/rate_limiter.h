#ifndef TAGFLEET_HTTP_RATE_LIMITER_H_
#define TAGFLEET_HTTP_RATE_LIMITER_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>

#include "common/token_bucket.h"

namespace tagfleet::http {

struct RateLimitOptions {
  // Sustained requests per second of one key (a remote address), and how many it may send at
  // once after a pause.
  double rate_per_s = 100.0;
  double burst = 200.0;
  // Keys tracked at most; beyond, the one unseen for longest is forgotten (it starts again with
  // a full bucket, as after a pause long enough to refill it).
  size_t max_keys = 4096;
};

// A token bucket per key. Thread-safe; O(1) per call.
class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RateLimiter(RateLimitOptions options);

  // Takes one token of `key`'s bucket at `now`: true if there was one. Otherwise false, and
  // *retry_after_s (if given) says when the next token comes.
  bool Allow(std::string_view key, Clock::time_point now, double* retry_after_s = nullptr);

  size_t tracked() const;
  uint64_t refused() const;
  const RateLimitOptions& options() const { return options_; }

 private:
  struct Bucket {
    std::string key;
    TokenBucket tokens;
  };
  using Lru = std::list<Bucket>;  // Most recently seen first.

  RateLimitOptions options_;
  mutable std::mutex mu_;
  Lru lru_;
  std::unordered_map<std::string_view, Lru::iterator> by_key_;  // Views into lru_'s keys.
  uint64_t refused_ = 0;
};

}  // namespace tagfleet::http

#endif  // TAGFLEET_HTTP_RATE_LIMITER_H_
