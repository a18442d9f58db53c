#include "http/rate_limiter.h"

#include <algorithm>

namespace tagfleet::http {

RateLimiter::RateLimiter(RateLimitOptions options) : options_(options) {
  options_.max_keys = std::max<size_t>(options_.max_keys, 1);
  options_.burst = std::max(options_.burst, 1.0);
}

bool RateLimiter::Allow(std::string_view key, Clock::time_point now, double* retry_after_s) {
  std::lock_guard lock(mu_);
  auto it = by_key_.find(key);
  if (it == by_key_.end()) {
    if (lru_.size() >= options_.max_keys) {
      by_key_.erase(lru_.back().key);
      lru_.pop_back();
    }
    lru_.push_front({std::string(key), TokenBucket(options_.burst, now)});
    it = by_key_.emplace(lru_.front().key, lru_.begin()).first;
  } else if (it->second != lru_.begin()) {
    lru_.splice(lru_.begin(), lru_, it->second);
  }
  TokenBucket& bucket = it->second->tokens;
  if (bucket.Take(1.0, options_.rate_per_s, options_.burst, now)) return true;
  ++refused_;
  if (retry_after_s != nullptr)
    *retry_after_s = bucket.WaitS(1.0, options_.rate_per_s, options_.burst);
  return false;
}

size_t RateLimiter::tracked() const {
  std::lock_guard lock(mu_);
  return lru_.size();
}

uint64_t RateLimiter::refused() const {
  std::lock_guard lock(mu_);
  return refused_;
}

}  // namespace tagfleet::http
