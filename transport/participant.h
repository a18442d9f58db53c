#ifndef TAGFLEET_TRANSPORT_PARTICIPANT_H_
#define TAGFLEET_TRANSPORT_PARTICIPANT_H_

#include "common/status.h"
#include "transport/dds_entity.h"
#include "transport/domain.h"
#include "transport/entity_handle.h"

namespace tagfleet::transport {

// A DDS domain participant; every topic, reader, writer and waitset of a process hangs off one.
// Cyclone reads its configuration from CYCLONEDDS_URI (deploy/cyclonedds/*.xml); without it
// Cyclone multicasts on the first interface, so Create logs a warning when it is unset.
// DDS Security is on when TAGFLEET_DDS_IDENTITY (security_properties.h) names an identity
// directory of deploy/security/make-credentials.sh; without it Create warns that it is off.
class Participant {
 public:
  [[nodiscard]] static StatusOr<Participant> Create(Domain domain = {});

  EntityHandle handle() const { return entity_.get(); }

 private:
  explicit Participant(DdsEntity entity) : entity_(std::move(entity)) {}
  DdsEntity entity_;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_PARTICIPANT_H_
