#include "services/mapper/snapshot_time.h"

#include <chrono>
#include <system_error>

#include "fingerprint_db/db_files.h"

namespace tagfleet::mapper {

double NewestSnapshotUnixSeconds(const std::filesystem::path& store_dir) {
  std::error_code ec;
  uint64_t newest = 0;
  for (std::filesystem::directory_iterator it(store_dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const db::DbFileName name = db::ParseDbFileName(it->path().filename().string());
    if (name.type == db::DbFileType::kSnapshot && name.number > newest) newest = name.number;
  }
  if (ec || newest == 0) return 0.0;
  const std::filesystem::file_time_type t =
      std::filesystem::last_write_time(store_dir / db::SnapshotFileName(newest), ec);
  if (ec) return 0.0;
  return std::chrono::duration<double>(std::chrono::file_clock::to_sys(t).time_since_epoch())
      .count();
}

}  // namespace tagfleet::mapper
