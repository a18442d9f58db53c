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
    lru_.push_front({std::string(key), options_.burst, now});
    it = by_key_.emplace(lru_.front().key, lru_.begin()).first;
  } else if (it->second != lru_.begin()) {
    lru_.splice(lru_.begin(), lru_, it->second);
  }
  Bucket& b = *it->second;
  const double elapsed_s = std::chrono::duration<double>(now - b.last).count();
  if (elapsed_s > 0.0) {
    b.tokens = std::min(options_.burst, b.tokens + elapsed_s * options_.rate_per_s);
    b.last = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return true;
  }
  ++refused_;
  if (retry_after_s != nullptr) {
    *retry_after_s = options_.rate_per_s > 0.0 ? (1.0 - b.tokens) / options_.rate_per_s : 1.0;
  }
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
