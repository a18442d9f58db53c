// Recovery from the previous snapshot and the log after it when the newest snapshot does not load.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_format.h"
#include "fingerprint_db/snapshot.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::ExpectRobot;
using testing::InternTags;
using testing::TempDir;
using testing::WriteRobot;

constexpr uint32_t kTags = 20;

// Robot "a": 60 messages, snapshot, 40 more, snapshot, 20 more.
void WriteTwoSnapshots(const std::string& dir) {
  auto store = FingerprintStore::Open(dir, testing::ManualSyncOptions());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  InternTags(**store, kTags);
  WriteRobot(**store, "a", 60, kTags);
  ASSERT_TRUE((*store)->Snapshot().ok());
  for (uint64_t seq = 61; seq <= 120; ++seq) {
    StatusOr<PutOutcome> put =
        seq % 2 ? (*store)->PutOdometry(seq, testing::OdometryFor("a", seq))
                : (*store)->PutInquiry(seq, testing::InquiryFor("a", seq, kTags));
    ASSERT_TRUE(put.ok());
    if (seq == 100) {
      ASSERT_TRUE((*store)->Snapshot().ok());
    }
  }
  ASSERT_TRUE((*store)->Close().ok());
}

TEST(SnapshotFallbackTest, ADamagedNewestSnapshotFallsBackToThePreviousOne) {
  TempDir dir;
  WriteTwoSnapshots(dir.path());
  const std::vector<uint64_t> snapshots = testing::FileNumbers(dir.path(), DbFileType::kSnapshot);
  ASSERT_EQ(snapshots.size(), 2u);
  const std::string newest = SnapshotFileName(snapshots[1]);
  testing::FlipByte(dir.Sub(newest), 0.5);

  auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  const RecoveryReport& report = (*store)->recovery_report();
  EXPECT_TRUE(report.snapshot_fallback);
  EXPECT_EQ(report.snapshot_number, snapshots[0]);
  EXPECT_EQ(report.unreadable_snapshots, std::vector<uint64_t>{snapshots[1]});
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_NE(report.warnings[0].find(newest), std::string::npos) << report.warnings[0];
  EXPECT_TRUE(std::filesystem::exists(dir.Sub(UnreadableFileName(newest))));
  EXPECT_FALSE(std::filesystem::exists(dir.Sub(newest)));
  EXPECT_EQ((*store)->DurableWatermark("a"), 120u);
  std::vector<uint64_t> inquiries;
  (*store)->VisitInquiries("a", [&](uint64_t seq, const slam::Inquiry& q) {
    inquiries.push_back(seq);
    EXPECT_EQ(q, testing::InquiryFor("a", seq, kTags));
  });
  EXPECT_EQ(inquiries.size(), 60u);

  // The set-aside file is not counted as the previous snapshot by later retention.
  ASSERT_TRUE((*store)->Snapshot().ok());
  ASSERT_TRUE((*store)->Close().ok());
  const std::vector<uint64_t> after = testing::FileNumbers(dir.path(), DbFileType::kSnapshot);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0], snapshots[0]);
  auto again = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_FALSE((*again)->recovery_report().snapshot_fallback);
  EXPECT_EQ((*again)->DurableWatermark("a"), 120u);
}

TEST(SnapshotFallbackTest, ADamagedOnlySnapshotFallsBackToTheWholeLog) {
  TempDir dir;
  {
    auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
    ASSERT_TRUE(store.ok());
    InternTags(**store, kTags);
    WriteRobot(**store, "a", 40, kTags);
    ASSERT_TRUE((*store)->Snapshot().ok());
    ASSERT_TRUE((*store)->Close().ok());
  }
  // One snapshot: the log from segment 1 is still all there.
  const std::vector<uint64_t> snapshots = testing::FileNumbers(dir.path(), DbFileType::kSnapshot);
  ASSERT_EQ(snapshots.size(), 1u);
  testing::FlipByte(dir.Sub(SnapshotFileName(snapshots[0])), 0.3);
  auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_TRUE((*store)->recovery_report().snapshot_fallback);
  EXPECT_EQ((*store)->recovery_report().snapshot_number, 0u);
  ExpectRobot(**store, "a", 40, kTags);
}

TEST(SnapshotFallbackTest, NoFallbackLeftIsDataLossNamingEverySnapshot) {
  TempDir dir;
  WriteTwoSnapshots(dir.path());
  const std::vector<uint64_t> snapshots = testing::FileNumbers(dir.path(), DbFileType::kSnapshot);
  ASSERT_EQ(snapshots.size(), 2u);
  testing::FlipByte(dir.Sub(SnapshotFileName(snapshots[0])), 0.5);
  testing::FlipByte(dir.Sub(SnapshotFileName(snapshots[1])), 0.5);
  auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find(SnapshotFileName(snapshots[0])), std::string::npos);
  EXPECT_NE(store.status().message().find(SnapshotFileName(snapshots[1])), std::string::npos);
  EXPECT_NE(store.status().message().find("no older snapshot or complete log"), std::string::npos)
      << store.status().message();
  // Nothing was renamed: a later fix (or `tagfleet db`) sees the directory as it was.
  EXPECT_EQ(testing::FileNumbers(dir.path(), DbFileType::kSnapshot), snapshots);
}

TEST(SnapshotFallbackTest, ANewerFormatSnapshotDoesNotFallBack) {
  TempDir dir;
  WriteTwoSnapshots(dir.path());
  const std::vector<uint64_t> snapshots = testing::FileNumbers(dir.path(), DbFileType::kSnapshot);
  const std::string path = dir.Sub(SnapshotFileName(snapshots[1]));
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    char version[4];
    PutFixed32(kFormatVersion + 1, version);
    f.seekp(8);
    f.write(version, 4);
  }
  auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("written by a newer tagfleet"), std::string::npos);
}

TEST(SnapshotFallbackTest, VerifyNamesTheDamageAndAWrongExtent) {
  TempDir dir;
  {
    auto store = FingerprintStore::Open(dir.path(), testing::ManualSyncOptions());
    ASSERT_TRUE(store.ok());
    InternTags(**store, kTags);
    WriteRobot(**store, "a", 30, kTags);
    ASSERT_TRUE((*store)->Snapshot().ok());
    ASSERT_TRUE((*store)->Close().ok());
  }
  const uint64_t number = testing::FileNumbers(dir.path(), DbFileType::kSnapshot).at(0);
  const std::string path = dir.Sub(SnapshotFileName(number));
  EXPECT_TRUE(VerifySnapshot(path, number, std::nullopt).ok());
  const SnapshotExtent right{1, kTags, 15, 15, 14};
  EXPECT_TRUE(VerifySnapshot(path, number, right).ok());
  SnapshotExtent wrong = right;
  wrong.inquiries = 16;
  const Status s = VerifySnapshot(path, number, wrong);
  EXPECT_EQ(s.code(), StatusCode::kDataLoss);
  EXPECT_NE(s.message().find("15 inquiries"), std::string::npos) << s.message();
  EXPECT_EQ(VerifySnapshot(path, number + 1, std::nullopt).code(), StatusCode::kDataLoss);
  testing::FlipByte(path, 0.6);
  const Status damaged = VerifySnapshot(path, number, std::nullopt);
  EXPECT_EQ(damaged.code(), StatusCode::kDataLoss);
  EXPECT_NE(damaged.message().find(path), std::string::npos);
  EXPECT_NE(damaged.message().find("offset"), std::string::npos);
}

}  // namespace
}  // namespace tagfleet::db
