#ifndef TAGFLEET_TRANSPORT_INSTANCE_TRACKER_H_
#define TAGFLEET_TRANSPORT_INSTANCE_TRACKER_H_

#include <cstddef>
#include <cstdint>
#include <unordered_map>

namespace tagfleet::transport {

// The instances of a keyed topic that each participant holds open (written and not yet
// unregistered or disposed), as the samples one reader takes show them. DDS keeps every open
// instance in the reader until its writer lets go of it, so this is what a participant that
// never unregisters costs the reader. For one thread (the subscriber's Take).
class InstanceTracker {
 public:
  // At most `max_instances` are remembered; past that the oldest knowledge is dropped all at
  // once (counts start again from what follows).
  explicit InstanceTracker(size_t max_instances) : max_instances_(max_instances) {}

  // A valid sample of `instance` from `participant` while the instance is alive.
  void Opened(uint64_t instance, uint64_t participant);
  // The instance is no longer alive (unregistered, disposed, or its writers are gone).
  void Closed(uint64_t instance);

  size_t open(uint64_t participant) const;
  size_t total() const { return owner_.size(); }

 private:
  size_t max_instances_;
  std::unordered_map<uint64_t, uint64_t> owner_;          // instance -> participant
  std::unordered_map<uint64_t, size_t> per_participant_;  // participant -> open instances
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_INSTANCE_TRACKER_H_
