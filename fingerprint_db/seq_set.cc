#include "fingerprint_db/seq_set.h"

#include <cassert>
#include <iterator>

namespace tagfleet::db {

bool SeqSet::Contains(uint64_t seq) const {
  if (seq >= 1 && seq <= prefix_) return true;
  auto it = above_.upper_bound(seq);
  if (it == above_.begin()) return false;
  --it;
  return seq <= it->second;
}

bool SeqSet::Insert(uint64_t seq) {
  assert(seq >= 1);
  if (Contains(seq)) return false;
  ++size_;
  if (seq == prefix_ + 1) {
    prefix_ = seq;
    // Absorb an interval that now touches the prefix.
    auto it = above_.begin();
    if (it != above_.end() && it->first == prefix_ + 1) {
      prefix_ = it->second;
      above_.erase(it);
    }
    return true;
  }
  // Above the prefix with a gap: merge with neighbouring intervals.
  auto next = above_.upper_bound(seq);
  uint64_t start = seq;
  uint64_t end = seq;
  if (next != above_.begin()) {
    auto prev = std::prev(next);
    if (prev->second + 1 == seq) {
      start = prev->first;
      above_.erase(prev);
    }
  }
  if (next != above_.end() && next->first == seq + 1) {
    end = next->second;
    above_.erase(next);
  }
  above_[start] = end;
  return true;
}

}  // namespace tagfleet::db
