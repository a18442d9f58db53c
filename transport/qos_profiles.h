#ifndef TAGFLEET_TRANSPORT_QOS_PROFILES_H_
#define TAGFLEET_TRANSPORT_QOS_PROFILES_H_

#include <dds/dds.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace tagfleet::transport {

struct QosDeleter {
  void operator()(dds_qos_t* qos) const noexcept { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

enum class Durability { kVolatile, kTransientLocal };
enum class History { kKeepLast, kKeepAll };

// The policies a topic fixes. Every endpoint of a topic, reader and writer alike, is created from
// the same profile: Cyclone's defaults differ between readers (best-effort) and writers
// (reliable), so relying on them would silently downgrade or fail to match.
struct QosProfile {
  // All tagfleet topics are reliable; only durability and history differ.
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  int32_t depth = 1;  // keep-last only
  // Bounds of keep-all histories; DDS_LENGTH_UNLIMITED (-1) means none.
  int32_t max_samples = DDS_LENGTH_UNLIMITED;
  int32_t max_instances = DDS_LENGTH_UNLIMITED;
  int32_t max_samples_per_instance = DDS_LENGTH_UNLIMITED;
  // How long a write may block on a full reader history before it fails as kUnavailable, in
  // seconds.
  double max_blocking_time_s = 0.1;

  bool operator==(const QosProfile&) const = default;
};

// Latest value per key, kept by the writer for late joiners (ack, trajectory, tag map, status).
constexpr QosProfile LatestValueProfile() {
  return QosProfile{
      .durability = Durability::kTransientLocal, .history = History::kKeepLast, .depth = 1};
}

// The latest `depth` samples per key, kept by the writer for late joiners (tag changes).
constexpr QosProfile RecentHistoryProfile(int32_t depth) {
  return QosProfile{
      .durability = Durability::kTransientLocal, .history = History::kKeepLast, .depth = depth};
}

// A stream per key where the reader may fall behind by up to `depth` samples before the oldest
// are overwritten.
constexpr QosProfile DeepStreamProfile(int32_t depth) {
  return QosProfile{
      .durability = Durability::kVolatile, .history = History::kKeepLast, .depth = depth};
}

// A stream per key where nothing is overwritten: a full reader history blocks the writer (flow
// control), and the limits keep a slow or stuck reader from exhausting memory.
constexpr QosProfile LosslessStreamProfile(int32_t max_samples_per_instance, int32_t max_instances,
                                           int32_t max_samples) {
  return QosProfile{.durability = Durability::kVolatile,
                    .history = History::kKeepAll,
                    .depth = 1,
                    .max_samples = max_samples,
                    .max_instances = max_instances,
                    .max_samples_per_instance = max_samples_per_instance};
}

// Builds the Cyclone QoS for `profile`. A non-empty `partition` confines the endpoint to that
// DDS partition (e.g. one site, or one test), which Cyclone honours on readers and writers.
QosPtr MakeQos(const QosProfile& profile, std::string_view partition = {});
// The same in several partitions at once (a reader of heartbeats: the plain one and every
// robot's). An empty name is the default partition, which Cyclone matches with a writer that
// has none; no name, or the empty name alone, leaves the default.
QosPtr MakeQos(const QosProfile& profile, const std::vector<std::string>& partitions);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_QOS_PROFILES_H_
