#ifndef TAGFLEET_COMMON_TOKEN_BUCKET_H_
#define TAGFLEET_COMMON_TOKEN_BUCKET_H_

#include <algorithm>
#include <chrono>

namespace tagfleet {

// `rate_per_s` tokens a second, held up to `burst`; starts full. The rate and burst are passed
// to every call rather than stored, so that a table of buckets under one policy stays small.
// Not thread-safe.
class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;

  TokenBucket(double burst, Clock::time_point now) : tokens_(burst), last_(now) {}

  // Refills up to `now`, then takes `cost` tokens if CanTake(cost, burst).
  bool Take(double cost, double rate_per_s, double burst, Clock::time_point now) {
    Refill(rate_per_s, burst, now);
    if (!CanTake(cost, burst)) return false;
    Charge(cost);
    return true;
  }

  // Adds the tokens earned from the last refill until `now`, up to `burst`.
  void Refill(double rate_per_s, double burst, Clock::time_point now) {
    const double elapsed_s = std::chrono::duration<double>(now - last_).count();
    if (elapsed_s <= 0.0) return;
    tokens_ = std::min(burst, tokens_ + elapsed_s * rate_per_s);
    last_ = now;
  }
  // Whether there are min(cost, burst) tokens. A cost above the burst thus passes once the
  // bucket is full and leaves it in debt, repaid at the rate before the next take: the long-run
  // rate holds, and a single large request is not refused forever.
  bool CanTake(double cost, double burst) const { return tokens_ >= std::min(cost, burst); }
  void Charge(double cost) { tokens_ -= cost; }

  // Seconds from the last refill until CanTake(cost, burst).
  double WaitS(double cost, double rate_per_s, double burst) const {
    const double missing = std::min(cost, burst) - tokens_;
    if (missing <= 0.0) return 0.0;
    return rate_per_s > 0.0 ? missing / rate_per_s : 1.0;
  }

  double tokens() const { return tokens_; }

 private:
  double tokens_;
  Clock::time_point last_;
};

}  // namespace tagfleet

#endif  // TAGFLEET_COMMON_TOKEN_BUCKET_H_
