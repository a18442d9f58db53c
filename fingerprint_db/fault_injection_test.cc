// Disk faults through an injected FileSystem (testing/faulty_file_system.h): a full disk, I/O
// errors on write and read, a failing fdatasync. Each checks that nothing acknowledged is lost
// and that the store recovers by itself or fails with a message naming the file.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/faulty_file_system.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::FaultyFileSystem;
using testing::OdometryFor;
using testing::TempDir;

// What the store acknowledged (on_durable), per robot.
struct Acks {
  std::mutex mu;
  std::map<std::string, uint64_t> seq;
  uint64_t Of(const std::string& robot) {
    std::lock_guard<std::mutex> lock(mu);
    return seq[robot];
  }
};

StoreOptions Options(FaultyFileSystem* fs, Acks* acks) {
  StoreOptions o;
  o.sync_interval_s = 0.002;
  o.retry_interval_s = 0.005;
  o.auto_snapshot_wal_bytes = 0;
  o.file_system = fs;
  o.on_durable = [acks](const std::vector<RobotWatermark>& advanced) {
    std::lock_guard<std::mutex> lock(acks->mu);
    for (const RobotWatermark& w : advanced)
      acks->seq[w.robot] = std::max(acks->seq[w.robot], w.seq);
  };
  return o;
}

bool WaitFor(const std::function<bool()>& done, int seconds = 20) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// Reopens with the kernel's file system and checks that odometry seqs 1..n of "r" are each there
// once, and that recovery found nothing damaged.
void ExpectStoredOnce(const std::string& dir, uint64_t n) {
  StoreOptions o;
  o.sync_interval_s = 0.0;
  auto store = FingerprintStore::Open(dir, o);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_FALSE((*store)->recovery_report().torn_tail_cut);
  EXPECT_EQ((*store)->recovery_report().duplicate_records, 0u);
  uint64_t expected = 1;
  (*store)->VisitOdometry("r", [&](uint64_t seq, const slam::OdometrySample&) {
    EXPECT_EQ(seq, expected);
    ++expected;
  });
  EXPECT_EQ(expected, n + 1);
  EXPECT_EQ((*store)->DurableWatermark("r"), n);
}

void FullDiskEpisode(int error) {
  TempDir dir;
  FaultyFileSystem fs;
  Acks acks;
  StoreOptions o = Options(&fs, &acks);
  o.max_pending_bytes = 16 << 10;
  uint64_t accepted = 0;
  {
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    for (uint64_t seq = 1; seq <= 200; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE(WaitFor([&] { return acks.Of("r") == 200; }));
    fs.write_error = error;
    ASSERT_TRUE((*store)->PutOdometry(201, OdometryFor("r", 201)).ok());
    ASSERT_TRUE(WaitFor([&] { return (*store)->Stats().degraded; }));
    // Puts go on into memory, unacknowledged, until max_pending_bytes; then Unavailable.
    uint64_t seq = 202;
    for (; seq <= 5000; ++seq) {
      StatusOr<PutOutcome> put = (*store)->PutOdometry(seq, OdometryFor("r", seq));
      if (!put.ok()) {
        EXPECT_EQ(put.status().code(), StatusCode::kUnavailable) << put.status().ToString();
        EXPECT_NE(put.status().message().find("waiting for its disk"), std::string::npos);
        break;
      }
    }
    accepted = seq - 1;
    ASSERT_LT(accepted, 5000u) << "the pending bound never refused a put";
    ASSERT_TRUE(WaitFor([&] { return fs.failed_writes > 3; }));
    const StoreStats degraded = (*store)->Stats();
    EXPECT_TRUE(degraded.degraded);
    EXPECT_GT(degraded.write_failures, 0u);
    EXPECT_FALSE(degraded.last_write_error.empty());
    EXPECT_EQ(acks.Of("r"), 200u) << "nothing written during the fault is acknowledged";
    EXPECT_EQ((*store)->DurableWatermark("r"), 200u);
    EXPECT_EQ((*store)->Snapshot().code(), StatusCode::kUnavailable);

    fs.write_error = 0;  // Space returns.
    ASSERT_TRUE(WaitFor([&] { return acks.Of("r") == accepted; }));
    EXPECT_FALSE((*store)->Stats().degraded);
    ASSERT_TRUE((*store)->PutOdometry(accepted + 1, OdometryFor("r", accepted + 1)).ok());
    ++accepted;
    ASSERT_TRUE((*store)->Close().ok());
  }
  ExpectStoredOnce(dir.path(), accepted);
}

TEST(FaultInjectionTest, FullDiskDegradesAndRecoversWhenSpaceReturns) { FullDiskEpisode(ENOSPC); }

TEST(FaultInjectionTest, WriteIoErrorsAreRetriedWithoutLoss) { FullDiskEpisode(EIO); }

TEST(FaultInjectionTest, AFailedFdatasyncAcknowledgesNothingAndTheGroupIsRewritten) {
  TempDir dir;
  FaultyFileSystem fs;
  Acks acks;
  StoreOptions o = Options(&fs, &acks);
  o.sync_interval_s = 0.0;  // Syncs only when asked, so the failure hits a known group.
  {
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok());
    for (uint64_t seq = 1; seq <= 50; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE((*store)->Sync().ok());
    for (uint64_t seq = 51; seq <= 120; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    fs.fdatasync_failures = 1;
    const Status failed = (*store)->Sync();
    EXPECT_FALSE(failed.ok());
    EXPECT_NE(failed.message().find("fdatasync"), std::string::npos) << failed.message();
    EXPECT_EQ(acks.Of("r"), 50u);
    EXPECT_TRUE((*store)->Stats().degraded);
    // The next attempt cuts the segment back to its synced length and writes the group again.
    ASSERT_TRUE((*store)->Sync().ok());
    EXPECT_EQ(acks.Of("r"), 120u);
    EXPECT_FALSE((*store)->Stats().degraded);
    ASSERT_TRUE((*store)->Close().ok());
  }
  ExpectStoredOnce(dir.path(), 120);
}

TEST(FaultInjectionTest, AFullDiskWhileStartingASegmentKeepsTheCurrentOne) {
  TempDir dir;
  FaultyFileSystem fs;
  Acks acks;
  StoreOptions o = Options(&fs, &acks);
  o.segment_bytes = 1024;
  {
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok());
    fs.create_error_path = "/wal-";
    fs.create_error = ENOSPC;
    for (uint64_t seq = 1; seq <= 300; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE(WaitFor([&] { return acks.Of("r") == 300; }));
    EXPECT_GT((*store)->Stats().rotation_failures, 0u);
    EXPECT_EQ((*store)->Stats().current_segment, 1u);
    fs.create_error = 0;
    for (uint64_t seq = 301; seq <= 400; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE(WaitFor([&] { return acks.Of("r") == 400; }));
    EXPECT_GT((*store)->Stats().current_segment, 1u);
    ASSERT_TRUE((*store)->Close().ok());
  }
  ExpectStoredOnce(dir.path(), 400);
}

TEST(FaultInjectionTest, AFullDiskDuringASnapshotFailsItAndLeavesTheStoreWorking) {
  TempDir dir;
  FaultyFileSystem fs;
  Acks acks;
  StoreOptions o = Options(&fs, &acks);
  {
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok());
    for (uint64_t seq = 1; seq <= 100; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    fs.create_error_path = ".snap.tmp";
    fs.create_error = ENOSPC;
    const Status s = (*store)->Snapshot();
    EXPECT_EQ(s.code(), StatusCode::kUnavailable) << s.ToString();
    EXPECT_FALSE((*store)->Stats().degraded);
    EXPECT_EQ(acks.Of("r"), 100u) << "the snapshot's sync still acknowledged the log";
    fs.create_error = 0;
    for (uint64_t seq = 101; seq <= 150; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE(WaitFor([&] { return acks.Of("r") == 150; }));
    ASSERT_TRUE((*store)->Snapshot().ok());
    ASSERT_TRUE((*store)->Close().ok());
  }
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_NE(ParseDbFileName(e.path().filename().string()).type, DbFileType::kTemporary);
  }
  ExpectStoredOnce(dir.path(), 150);
}

TEST(FaultInjectionTest, AReadErrorDuringRecoveryIsAnErrorNamingTheFileOrAFallback) {
  TempDir dir;
  {
    StoreOptions o;
    o.sync_interval_s = 0.0;
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok());
    for (uint64_t seq = 1; seq <= 60; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE((*store)->Snapshot().ok());
    for (uint64_t seq = 61; seq <= 80; ++seq) {
      ASSERT_TRUE((*store)->PutOdometry(seq, OdometryFor("r", seq)).ok());
    }
    ASSERT_TRUE((*store)->Close().ok());
  }
  FaultyFileSystem fs;
  Acks acks;
  // EIO reading the log: a clear error naming the segment, not a SIGBUS.
  fs.read_error_path = "/wal-0000000000000002.log";
  fs.read_error = EIO;
  StoreOptions o = Options(&fs, &acks);
  auto failed = FingerprintStore::Open(dir.path(), o);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.status().message().find("wal-0000000000000002.log"), std::string::npos)
      << failed.status().ToString();
  EXPECT_NE(failed.status().message().find("Input/output error"), std::string::npos);
  // EIO reading the snapshot: the whole log from segment 1 stands in.
  fs.read_error = 0;
  fs.read_error_path = ".snap";
  fs.read_error = EIO;
  auto fell_back = FingerprintStore::Open(dir.path(), o);
  ASSERT_TRUE(fell_back.ok()) << fell_back.status().ToString();
  EXPECT_TRUE((*fell_back)->recovery_report().snapshot_fallback);
  EXPECT_EQ((*fell_back)->DurableWatermark("r"), 80u);
  EXPECT_GT(fs.failed_reads, 0);
}

}  // namespace
}  // namespace tagfleet::db
