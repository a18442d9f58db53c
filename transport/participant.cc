#include "transport/participant.h"

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "transport/security_properties.h"

namespace tagfleet::transport {
namespace {

// Where the build found Cyclone's security plugins (transport/CMakeLists.txt); Debian installs
// them outside the loader's path, so Cyclone's default (the bare name) would not find them.
#ifdef TAGFLEET_DDS_SECURITY_PLUGIN_DIR
constexpr const char* kPluginDir = TAGFLEET_DDS_SECURITY_PLUGIN_DIR;
#else
constexpr const char* kPluginDir = "";
#endif

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

}  // namespace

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
  const char* identity = std::getenv(kIdentityEnv);
  QosPtr qos;
  if (identity != nullptr && *identity != '\0') {
    StatusOr<std::vector<SecurityProperty>> props = ReadSecurityProperties(identity, kPluginDir);
    if (!props.ok()) return props.status().WithContext(std::string(kIdentityEnv));
    qos.reset(dds_create_qos());
    for (const SecurityProperty& p : *props)
      dds_qset_prop(qos.get(), p.name.c_str(), p.value.c_str());
  } else {
    spdlog::warn(
        "DDS Security is off ({} is not set): any process that reaches this network can join "
        "the fleet, read everything and publish as any robot or service (docs/security.md)",
        kIdentityEnv);
  }
  const dds_entity_t created = dds_create_participant(domain_id, qos.get(), nullptr);
  if (created < 0 && qos != nullptr) {
    // Cyclone reports every security failure as a generic error; its log line above names it.
    return FailedPreconditionError(
        std::string("dds_create_participant: DDS Security refused identity ") + identity +
        " (Cyclone's error above says why: e.g. an expired or untrusted certificate, or "
        "permissions not signed by the permissions CA)");
  }
  TAGFLEET_ASSIGN_OR_RETURN(DdsEntity entity,
                            DdsEntity::FromCreate(created, "dds_create_participant"));
  if (qos != nullptr) spdlog::info("DDS Security on: identity {}", identity);
  return Participant(std::move(entity));
}

}  // namespace tagfleet::transport
