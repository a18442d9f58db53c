#include "transport/sequence_tracker.h"

#include <fmt/format.h>

namespace tagfleet::transport {

CheckResult SequenceTracker::Check(std::string_view source, uint64_t seq, double stamp_s) const {
  auto it = last_.find(source);
  if (it == last_.end()) {
    if (last_.size() >= max_sources_) {
      return Rejection{RejectReason::kOutOfRange,
                       fmt::format("more than {} sources on one topic", max_sources_)};
    }
    return std::nullopt;
  }
  if (seq <= it->second.seq) {
    return Rejection{RejectReason::kStaleSeq,
                     fmt::format("seq {} <= last accepted {}", seq, it->second.seq)};
  }
  if (stamp_s < it->second.stamp_s) {
    return Rejection{
        RejectReason::kStampBackwards,
        fmt::format("stamp {:.6f} s < last accepted {:.6f} s", stamp_s, it->second.stamp_s)};
  }
  return std::nullopt;
}

void SequenceTracker::Accept(std::string_view source, uint64_t seq, double stamp_s) {
  auto it = last_.find(source);
  if (it == last_.end()) it = last_.emplace(std::string(source), Last{}).first;
  it->second = Last{seq, stamp_s};
}

std::optional<uint64_t> SequenceTracker::last_seq(std::string_view source) const {
  auto it = last_.find(source);
  if (it == last_.end()) return std::nullopt;
  return it->second.seq;
}

}  // namespace tagfleet::transport
