#include "services/inventory/change_log.h"

namespace tagfleet::inventory {

ChangeLog::AddResult ChangeLog::Add(const transport::TagChangeMsg& change) {
  if (auto it = by_seq_.find(change.seq); it != by_seq_.end()) {
    if (it->second == change) return AddResult::kDuplicate;
    it->second = change;
    return AddResult::kReplaced;
  }
  if (by_seq_.size() >= max_changes_) {
    if (change.seq < by_seq_.begin()->first) return AddResult::kTooOld;
    by_seq_.erase(by_seq_.begin());
    ++evicted_;
  }
  by_seq_.emplace(change.seq, change);
  return AddResult::kAdded;
}

std::vector<transport::TagChangeMsg> ChangeLog::Select(const ChangeFilter& filter,
                                                       size_t* matched) const {
  std::vector<transport::TagChangeMsg> out;
  size_t n = 0;
  for (auto it = by_seq_.upper_bound(filter.after_seq); it != by_seq_.end(); ++it) {
    const transport::TagChangeMsg& c = it->second;
    if (c.detected_s < filter.since_s) continue;
    if (filter.kind_mask != 0 && (filter.kind_mask & transport::TagChangeKindBit(c.kind)) == 0)
      continue;
    ++n;
    if (out.size() < filter.limit) out.push_back(c);
  }
  if (matched != nullptr) *matched = n;
  return out;
}

}  // namespace tagfleet::inventory
