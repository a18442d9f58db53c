#ifndef TAGFLEET_SERVICES_INVENTORY_CHANGE_LOG_H_
#define TAGFLEET_SERVICES_INVENTORY_CHANGE_LOG_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "transport/messages.h"

namespace tagfleet::inventory {

// What a changes query selects: detected_s >= since_s, a kind in kind_mask
// (transport::TagChangeKindBit; 0 = every kind), seq > after_seq; at most `limit`, in seq order.
struct ChangeFilter {
  double since_s = 0.0;
  uint32_t kind_mask = 0;
  uint64_t after_seq = 0;
  size_t limit = 100;
};

// The inventory's copy of the mapper's tag changes (tagfleet/tag_change): at most `max_changes`
// events, the newest by seq; one per seq.
//
// A seq names one change for good: a re-delivered history (the writer's transient-local
// history after a reconnect) and a restarted mapper that detects the same changes again under
// the same seqs are not doubled. A sample with a held seq but other content (a restarted
// mapper's re-estimated positions, its new map_version) replaces the held one, as the latest
// tag map entry of an EPC does. Not thread-safe.
class ChangeLog {
 public:
  enum class AddResult {
    kAdded,
    kDuplicate,  // This seq is held with exactly this content.
    kReplaced,   // This seq is held; its content is now the sample's.
    kTooOld,     // The log is full and the seq is older than every change held: not kept.
  };

  explicit ChangeLog(size_t max_changes = 100000)
      : max_changes_(max_changes < 1 ? 1 : max_changes) {}

  AddResult Add(const transport::TagChangeMsg& change);

  // The changes `filter` selects; *matched (if given) receives how many it selects without the
  // limit.
  std::vector<transport::TagChangeMsg> Select(const ChangeFilter& filter, size_t* matched) const;

  size_t size() const { return by_seq_.size(); }
  bool empty() const { return by_seq_.empty(); }
  size_t max_changes() const { return max_changes_; }
  // The map_version of the change with the highest seq; 0 when empty.
  uint64_t map_version() const {
    return by_seq_.empty() ? 0 : by_seq_.rbegin()->second.map_version;
  }
  // Changes dropped because the log was full (the oldest first).
  uint64_t evicted() const { return evicted_; }

 private:
  size_t max_changes_;
  std::map<uint64_t, transport::TagChangeMsg> by_seq_;
  uint64_t evicted_ = 0;
};

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_CHANGE_LOG_H_
