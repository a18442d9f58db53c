#ifndef TAGFLEET_TRANSPORT_WAITSET_H_
#define TAGFLEET_TRANSPORT_WAITSET_H_

#include <chrono>

#include "common/status.h"
#include "transport/dds_entity.h"
#include "transport/entity_handle.h"
#include "transport/participant.h"

namespace tagfleet::transport {

// Waits on several subscribers at once (attach their read_condition()), and can be woken from
// another thread, e.g. to shut a service loop down without polling.
class WaitSet {
 public:
  [[nodiscard]] static StatusOr<WaitSet> Create(const Participant& participant);

  // `condition` must outlive its attachment or be deleted first (Cyclone then detaches it).
  [[nodiscard]] Status Attach(EntityHandle condition);

  // Blocks until an attached condition triggers, Wake() is called, or the timeout passes.
  // True unless the timeout passed. A Wake() is consumed by the Wait it ends.
  [[nodiscard]] StatusOr<bool> Wait(std::chrono::milliseconds timeout);

  // Thread-safe; ends the current Wait, or the next one if none is running.
  [[nodiscard]] Status Wake();

 private:
  WaitSet(DdsEntity waitset, DdsEntity guard)
      : waitset_(std::move(waitset)), guard_(std::move(guard)) {}
  DdsEntity waitset_;
  DdsEntity guard_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_WAITSET_H_
