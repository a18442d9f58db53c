#include "services/mapper/robot_limits.h"

#include <fmt/format.h>

#include <cmath>

namespace tagfleet::mapper {
namespace {

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

Status RobotLimitOptions::Validate() const {
  if (!NonNegativeFinite(new_tags_per_s))
    return InvalidArgumentError("--max-new-tags-per-s must be >= 0");
  if (!(std::isfinite(new_tags_burst) && new_tags_burst >= 1.0))
    return InvalidArgumentError("--new-tags-burst must be >= 1");
  if (!NonNegativeFinite(inquiries_per_s))
    return InvalidArgumentError("--max-inquiries-per-s must be >= 0");
  if (!(std::isfinite(inquiry_burst) && inquiry_burst >= 1.0))
    return InvalidArgumentError("--inquiry-burst must be >= 1");
  return Status::Ok();
}

transport::CheckResult RobotLimits::AdmitInquiry(std::string_view robot, size_t new_tags,
                                                 Clock::time_point now) {
  if (options_.inquiries_per_s <= 0.0 && options_.new_tags_per_s <= 0.0) return std::nullopt;
  auto it = robots_.find(robot);
  if (it == robots_.end()) {
    if (robots_.size() >= options_.max_robots) {
      return transport::Rejection{transport::RejectReason::kOverLimit,
                                  fmt::format("more than {} robots", options_.max_robots)};
    }
    it = robots_
             .emplace(std::string(robot), Budget{TokenBucket(options_.inquiry_burst, now),
                                                 TokenBucket(options_.new_tags_burst, now)})
             .first;
  }
  Budget& b = it->second;
  const RobotLimitOptions& o = options_;
  const auto tags = static_cast<double>(new_tags);
  // Both budgets are checked before either is charged, so a refusal costs nothing.
  if (o.inquiries_per_s > 0.0) {
    b.inquiries.Refill(o.inquiries_per_s, o.inquiry_burst, now);
    if (!b.inquiries.CanTake(1.0, o.inquiry_burst)) {
      limited_inquiry_rate_.fetch_add(1, std::memory_order_relaxed);
      return transport::Rejection{
          transport::RejectReason::kOverLimit,
          fmt::format("inquiry rate over {:g}/s (burst {:g})", o.inquiries_per_s, o.inquiry_burst)};
    }
  }
  if (o.new_tags_per_s > 0.0 && new_tags > 0) {
    b.new_tags.Refill(o.new_tags_per_s, o.new_tags_burst, now);
    if (!b.new_tags.CanTake(tags, o.new_tags_burst)) {
      limited_new_tags_.fetch_add(1, std::memory_order_relaxed);
      return transport::Rejection{transport::RejectReason::kOverLimit,
                                  fmt::format("{} new EPCs, over the budget of {:g}/s (burst {:g})",
                                              new_tags, o.new_tags_per_s, o.new_tags_burst)};
    }
    b.new_tags.Charge(tags);
  }
  if (o.inquiries_per_s > 0.0) b.inquiries.Charge(1.0);
  return std::nullopt;
}

}  // namespace tagfleet::mapper
