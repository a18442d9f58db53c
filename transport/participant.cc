#include "transport/participant.h"

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <string>

namespace tagfleet::transport {

StatusOr<Participant> Participant::Create(Domain domain) {
  if (!domain.is_default() && domain.id() > static_cast<uint32_t>(Domain::kMaxId))
    return InvalidArgumentError("DDS domain " + std::to_string(domain.id()) + " is not in 0.." +
                                std::to_string(Domain::kMaxId));
  const dds_domainid_t domain_id = domain.is_default() ? DDS_DOMAIN_DEFAULT : domain.id();
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    spdlog::warn(
        "CYCLONEDDS_URI is not set: Cyclone DDS will use multicast on its default interface; "
        "set it to a file under deploy/cyclonedds/");
  }
  TAGFLEET_ASSIGN_OR_RETURN(
      DdsEntity entity, DdsEntity::FromCreate(dds_create_participant(domain_id, nullptr, nullptr),
                                              "dds_create_participant"));
  return Participant(std::move(entity));
}

}  // namespace tagfleet::transport
