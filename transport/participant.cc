#include "transport/participant.h"

#include <spdlog/spdlog.h>

#include <cstdlib>

namespace tagfleet::transport {

StatusOr<Participant> Participant::Create(dds_domainid_t domain_id) {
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
