#ifndef TAGFLEET_SERVICES_MAPPER_ROBOT_LIMITS_H_
#define TAGFLEET_SERVICES_MAPPER_ROBOT_LIMITS_H_

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "common/status.h"
#include "common/token_bucket.h"
#include "transport/rejection.h"

// The mapper's budgets per robot id (docs/mapper.md, "Limits per robot"). With DDS Security a
// robot id is bound to one identity (its partition, docs/security.md), so these are limits per
// authenticated robot: a robot over its budget is slowed down, and no other robot is.
namespace tagfleet::mapper {

struct RobotLimitOptions {
  // New EPCs (ones the mapper has never received) a robot may add: `new_tags_per_s` sustained,
  // `new_tags_burst` at once. A robot exploring at 1 m/s with a reach of 3 m each side, past
  // shelves of 15 tags/m², meets about 90 new tags a second; the burst takes a first drive
  // through a site replayed faster than real time. 0 per second: no limit.
  double new_tags_per_s = 100.0;
  double new_tags_burst = 50000.0;
  // Inquiries a second, resends included. A reader's inquiry cycle is tens of milliseconds, so
  // a live robot sends a few to a few tens a second; the burst takes an agent's resend of a
  // spool after an outage, or a recorded drive replayed as fast as it goes. 0: no limit.
  double inquiries_per_s = 200.0;
  double inquiry_burst = 30000.0;
  size_t max_robots = 1024;  // Robots with a budget; beyond, a new robot is refused.

  [[nodiscard]] Status Validate() const;
};

struct RobotLimitCounters {
  uint64_t limited_new_tags = 0;
  uint64_t limited_inquiry_rate = 0;
};

// One thread admits (the subscriber's Take); counters() may be read from any.
class RobotLimits {
 public:
  using Clock = TokenBucket::Clock;

  explicit RobotLimits(RobotLimitOptions options) : options_(options) {}

  // Whether the robot may send one more inquiry carrying `new_tags` EPCs never received before.
  // A refusal (kOverLimit) charges nothing: the agent resends the inquiry, since the mapper does
  // not acknowledge it, and it is admitted once the robot's budget has refilled.
  transport::CheckResult AdmitInquiry(std::string_view robot, size_t new_tags,
                                      Clock::time_point now);

  RobotLimitCounters counters() const {
    return {limited_new_tags_.load(std::memory_order_relaxed),
            limited_inquiry_rate_.load(std::memory_order_relaxed)};
  }
  const RobotLimitOptions& options() const { return options_; }

 private:
  struct Budget {
    TokenBucket inquiries;
    TokenBucket new_tags;
  };

  RobotLimitOptions options_;
  std::map<std::string, Budget, std::less<>> robots_;
  std::atomic<uint64_t> limited_new_tags_{0};
  std::atomic<uint64_t> limited_inquiry_rate_{0};
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_ROBOT_LIMITS_H_
