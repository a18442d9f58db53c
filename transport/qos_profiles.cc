#include "transport/qos_profiles.h"

#include <cmath>
#include <string>
#include <vector>

namespace tagfleet::transport {

QosPtr MakeQos(const QosProfile& profile, std::string_view partition) {
  return MakeQos(profile, std::vector<std::string>{std::string(partition)});
}

QosPtr MakeQos(const QosProfile& profile, const std::vector<std::string>& partitions) {
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(
      qos.get(), DDS_RELIABILITY_RELIABLE,
      static_cast<dds_duration_t>(std::llround(profile.max_blocking_time_s * DDS_NSECS_IN_SEC)));
  dds_qset_durability(qos.get(), profile.durability == Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  if (profile.durability == Durability::kTransientLocal && profile.history == History::kKeepLast) {
    // What a writer keeps for late joiners is its durability service history, not its history:
    // Cyclone keeps durability_service.history.depth samples per instance (default 1).
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, profile.depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  if (profile.history == History::kKeepAll) {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.depth);
  }
  dds_qset_resource_limits(qos.get(), profile.max_samples, profile.max_instances,
                           profile.max_samples_per_instance);
  // Stated although it is Cyclone's default: request/reply writers unregister each key after
  // writing it, and the implied dispose lets readers free the instance once it is taken.
  dds_qset_writer_data_lifecycle(qos.get(), true);
  if (partitions.size() > 1 || (partitions.size() == 1 && !partitions[0].empty())) {
    std::vector<const char*> names;
    for (const std::string& p : partitions) names.push_back(p.c_str());
    dds_qset_partition(qos.get(), static_cast<uint32_t>(names.size()), names.data());
  }
  return qos;
}

}  // namespace tagfleet::transport
