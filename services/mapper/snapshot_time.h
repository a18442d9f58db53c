#ifndef TAGFLEET_SERVICES_MAPPER_SNAPSHOT_TIME_H_
#define TAGFLEET_SERVICES_MAPPER_SNAPSHOT_TIME_H_

#include <filesystem>

namespace tagfleet::mapper {

// Wall-clock time (Unix seconds) the newest snapshot file in the store directory `store_dir` was
// written (its modification time), or 0 if it holds none or its time cannot be read. The store
// takes snapshots on its own as well (after enough log), so the directory, not the mapper's
// snapshot thread, knows the newest one.
double NewestSnapshotUnixSeconds(const std::filesystem::path& store_dir);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_SNAPSHOT_TIME_H_
