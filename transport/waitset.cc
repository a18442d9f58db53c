#include "transport/waitset.h"

#include <dds/dds.h>

namespace tagfleet::transport {

StatusOr<WaitSet> WaitSet::Create(const Participant& participant) {
  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity waitset,
      DdsEntity::FromCreate(dds_create_waitset(participant.handle()), "dds_create_waitset"));
  TAGFLEET_ASSIGN_OR_RETURN(DdsEntity guard,
                            DdsEntity::FromCreate(dds_create_guardcondition(participant.handle()),
                                                  "dds_create_guardcondition"));
  TAGFLEET_RETURN_IF_ERROR(
      DdsCheck(dds_waitset_attach(waitset.get(), guard.get(), 0), "dds_waitset_attach"));
  return WaitSet(std::move(waitset), std::move(guard));
}

Status WaitSet::Attach(EntityHandle condition) {
  return DdsCheck(dds_waitset_attach(waitset_.get(), condition, 0), "dds_waitset_attach");
}

StatusOr<bool> WaitSet::Wait(std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(timeout.count()));
  if (rc < 0) return DdsError(rc, "dds_waitset_wait");
  bool woken = false;
  TAGFLEET_RETURN_IF_ERROR(
      DdsCheck(dds_take_guardcondition(guard_.get(), &woken), "dds_take_guardcondition"));
  return rc > 0;
}

Status WaitSet::Wake() {
  return DdsCheck(dds_set_guardcondition(guard_.get(), true), "dds_set_guardcondition");
}

}  // namespace tagfleet::transport
