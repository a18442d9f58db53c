#include "fingerprint_db/db_check.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::ExpectRobot;
using testing::InternTags;
using testing::TempDir;
using testing::WriteRobot;

constexpr uint32_t kTags = 20;

// Robot "a" with 80 messages over two snapshots.
void MakeStore(const std::string& dir) {
  auto store = FingerprintStore::Open(dir, testing::ManualSyncOptions());
  ASSERT_TRUE(store.ok());
  InternTags(**store, kTags);
  WriteRobot(**store, "a", 40, kTags);
  ASSERT_TRUE((*store)->Snapshot().ok());
  ASSERT_TRUE((*store)->Close().ok());
  auto again = FingerprintStore::Open(dir, testing::ManualSyncOptions());
  ASSERT_TRUE(again.ok());
  for (uint64_t seq = 41; seq <= 80; ++seq) {
    ASSERT_TRUE((*again)->PutOdometry(seq, testing::OdometryFor("a", seq)).ok());
  }
  ASSERT_TRUE((*again)->Snapshot().ok());
  ASSERT_TRUE((*again)->Close().ok());
}

TEST(DbCheckTest, AnIntactStoreHasNoProblemsAndCheckChangesNothing) {
  TempDir dir;
  MakeStore(dir.path());
  std::vector<std::string> before;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    before.push_back(e.path().filename().string() + ":" +
                     std::to_string(std::filesystem::file_size(e.path())));
  }
  StatusOr<DbCheckReport> report = CheckDatabase(dir.path());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_TRUE(report->opens) << report->open_error;
  EXPECT_EQ(report->problems(), 0u);
  ASSERT_EQ(report->watermarks.size(), 1u);
  EXPECT_EQ(report->watermarks[0].seq, 80u);
  EXPECT_EQ(report->stats.inquiries, 20u);
  std::vector<std::string> after;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    after.push_back(e.path().filename().string() + ":" +
                    std::to_string(std::filesystem::file_size(e.path())));
  }
  EXPECT_EQ(after, before);
}

TEST(DbCheckTest, ADamagedSnapshotIsNamedAndRepairFallsBackWithoutLoss) {
  TempDir dir;
  MakeStore(dir.path());
  const std::string snapshot =
      SnapshotFileName(testing::FileNumbers(dir.path(), DbFileType::kSnapshot).back());
  testing::FlipByte(dir.Sub(snapshot), 0.5, 0x7f);
  StatusOr<DbCheckReport> report = CheckDatabase(dir.path());
  ASSERT_TRUE(report.ok());
  EXPECT_TRUE(report->opens) << "the previous snapshot and the log stand in";
  EXPECT_EQ(report->problems(), 1u);
  bool named = false;
  for (const DbFileReport& f : report->files) {
    if (f.name == snapshot) {
      named = f.problem.find("offset") != std::string::npos;
      EXPECT_FALSE(f.problem.empty());
    }
  }
  EXPECT_TRUE(named);
  ASSERT_FALSE(report->recovery.warnings.empty());
  EXPECT_NE(report->recovery.warnings[0].find("on open: snapshot " + snapshot), std::string::npos)
      << report->recovery.warnings[0];
  EXPECT_TRUE(std::filesystem::exists(dir.Sub(snapshot))) << "check must not change anything";

  StatusOr<DbCheckReport> repaired = RepairDatabase(dir.path());
  ASSERT_TRUE(repaired.ok()) << repaired.status().ToString();
  EXPECT_EQ(repaired->problems(), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir.Sub(UnreadableFileName(snapshot))));
  auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_TRUE(store.ok());
  EXPECT_EQ((*store)->DurableWatermark("a"), 80u);
}

TEST(DbCheckTest, DamageInTheLiveLogIsNotRepairable) {
  TempDir dir;
  {
    auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
    ASSERT_TRUE(store.ok());
    InternTags(**store, kTags);
    WriteRobot(**store, "a", 40, kTags);
    ASSERT_TRUE((*store)->Close().ok());
  }
  const std::string segment =
      WalSegmentFileName(testing::FileNumbers(dir.path(), DbFileType::kWalSegment).back());
  testing::FlipByte(dir.Sub(segment), 0.4, 0x7f);
  StatusOr<DbCheckReport> report = CheckDatabase(dir.path());
  ASSERT_TRUE(report.ok());
  EXPECT_FALSE(report->opens);
  EXPECT_NE(report->open_error.find(segment), std::string::npos) << report->open_error;
  EXPECT_GE(report->problems(), 2u);
  StatusOr<DbCheckReport> repaired = RepairDatabase(dir.path());
  ASSERT_FALSE(repaired.ok());
  EXPECT_EQ(repaired.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(repaired.status().message().find("without losing acknowledged data"),
            std::string::npos);
}

TEST(DbCheckTest, BackupOfALiveStoreOpensWithEverythingDurableAtTheEnd) {
  TempDir dir;
  TempDir out;
  StoreOptions o;
  o.sync_interval_s = 0.001;
  o.segment_bytes = 2048;  // Rotations while the backup copies.
  o.auto_snapshot_wal_bytes = 16 << 10;
  auto store = FingerprintStore::Open(dir.path(), o);
  ASSERT_TRUE(store.ok());
  InternTags(**store, kTags);
  std::atomic<bool> stop{false};
  // The writer stops at a cap as well: where the backup copies slowly (sanitizer builds) an
  // unbounded writer with 2 KiB segments and frequent snapshots fills the disk before the
  // backup's passes settle. 20000 records are several hundred rotations, far more than one
  // backup takes in an optimised build.
  constexpr uint64_t kMaxRecords = 20000;
  std::thread writer([&] {
    for (uint64_t seq = 1; !stop && seq <= kMaxRecords; ++seq) {
      if (!(*store)->PutOdometry(seq, testing::OdometryFor("a", seq)).ok()) return;
    }
  });
  while ((*store)->DurableWatermark("a") < 2000) std::this_thread::yield();
  const uint64_t durable_before = (*store)->DurableWatermark("a");
  StatusOr<DbCheckReport> backup = BackupDatabase(dir.path(), out.Sub("copy"));
  stop = true;
  writer.join();
  ASSERT_TRUE(backup.ok()) << backup.status().ToString();
  EXPECT_TRUE(backup->opens) << backup->open_error;
  EXPECT_EQ(backup->problems(), 0u);
  ASSERT_TRUE((*store)->Close().ok());
  auto copy = FingerprintStore::Open(out.Sub("copy"), testing::ManualSyncOptions());
  ASSERT_TRUE(copy.ok()) << copy.status().ToString();
  const uint64_t copied = (*copy)->DurableWatermark("a");
  EXPECT_GE(copied, durable_before);
  uint64_t expected = 1;
  (*copy)->VisitOdometry(
      "a", [&](uint64_t seq, const slam::OdometrySample&) { EXPECT_EQ(seq, expected++); });
  EXPECT_EQ(BackupDatabase(dir.path(), out.Sub("copy")).status().code(),
            StatusCode::kFailedPrecondition)
      << "an existing destination is refused";
}

}  // namespace
}  // namespace tagfleet::db
