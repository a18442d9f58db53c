#include "transport/instance_tracker.h"

namespace tagfleet::transport {

void InstanceTracker::Opened(uint64_t instance, uint64_t participant) {
  if (owner_.count(instance) != 0) return;
  if (owner_.size() >= max_instances_) {
    owner_.clear();
    per_participant_.clear();
  }
  owner_.emplace(instance, participant);
  ++per_participant_[participant];
}

void InstanceTracker::Closed(uint64_t instance) {
  auto it = owner_.find(instance);
  if (it == owner_.end()) return;
  auto p = per_participant_.find(it->second);
  if (p != per_participant_.end() && --p->second == 0) per_participant_.erase(p);
  owner_.erase(it);
}

size_t InstanceTracker::open(uint64_t participant) const {
  auto it = per_participant_.find(participant);
  return it == per_participant_.end() ? 0 : it->second;
}

}  // namespace tagfleet::transport
