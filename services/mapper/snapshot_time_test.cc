#include "services/mapper/snapshot_time.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>

#include "fingerprint_db/db_files.h"

namespace tagfleet::mapper {
namespace {

namespace fs = std::filesystem;

double UnixSeconds(fs::file_time_type t) {
  return std::chrono::duration<double>(std::chrono::file_clock::to_sys(t).time_since_epoch())
      .count();
}

TEST(SnapshotTimeTest, TheNewestSnapshotFilesTimeOrZero) {
  const fs::path dir = fs::temp_directory_path() / ("snapshot_time_" + std::to_string(getpid()));
  fs::remove_all(dir);
  EXPECT_EQ(NewestSnapshotUnixSeconds(dir), 0.0) << "no directory";
  fs::create_directories(dir);
  auto touch = [&](const std::string& name, std::chrono::seconds ago) {
    std::ofstream(dir / name) << "x";
    fs::last_write_time(dir / name, fs::file_time_type::clock::now() - ago);
    return UnixSeconds(fs::last_write_time(dir / name));
  };
  touch(db::WalSegmentFileName(12), std::chrono::seconds(1));
  EXPECT_EQ(NewestSnapshotUnixSeconds(dir), 0.0) << "segments are no snapshot";
  touch(db::SnapshotFileName(3), std::chrono::seconds(600));
  const double newest = touch(db::SnapshotFileName(9), std::chrono::seconds(120));
  touch(db::TemporaryFileName(db::SnapshotFileName(10)), std::chrono::seconds(2));
  EXPECT_DOUBLE_EQ(NewestSnapshotUnixSeconds(dir), newest) << "by number, not by time";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tagfleet::mapper
