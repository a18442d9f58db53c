#include "fingerprint_db/fingerprint_store.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <thread>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::CombinedOf;
using testing::FingerprintFor;
using testing::InquiryFor;
using testing::InternTags;
using testing::OdometryFor;
using testing::TempDir;

constexpr uint32_t kTags = 30;

StoreOptions ManualSync() {
  StoreOptions o;
  o.sync_interval_s = 0.0;
  return o;
}

std::unique_ptr<FingerprintStore> OpenOrDie(const std::string& dir, StoreOptions o = ManualSync()) {
  StatusOr<std::unique_ptr<FingerprintStore>> s = FingerprintStore::Open(dir, std::move(o));
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  return s.ok() ? std::move(s).value() : nullptr;
}

void WriteRobot(FingerprintStore& store, const std::string& robot, uint64_t n) {
  testing::WriteRobot(store, robot, n, kTags);
}
void ExpectRobot(const FingerprintStore& store, const std::string& robot, uint64_t n) {
  testing::ExpectRobot(store, robot, n, kTags);
}

TEST(FingerprintStoreTest, StoresAndRecoversEverything) {
  TempDir dir;
  {
    auto store = OpenOrDie(dir.path());
    InternTags(*store, kTags);
    WriteRobot(*store, "robot-a", 40);
    WriteRobot(*store, "robot-b", 25);
    ExpectRobot(*store, "robot-a", 40);
    ASSERT_TRUE(store->Close().ok());
  }
  auto store = OpenOrDie(dir.path());
  EXPECT_EQ(store->recovery_report().duplicate_records, 0u);
  EXPECT_TRUE(store->recovery_report().warnings.empty());
  EXPECT_EQ(store->Robots(), (std::vector<std::string>{"robot-a", "robot-b"}));
  EXPECT_EQ(store->Tags().size(), kTags);
  EXPECT_EQ(store->num_antennas(), 2u);
  ExpectRobot(*store, "robot-a", 40);
  ExpectRobot(*store, "robot-b", 25);
  // Everything recovered is durable.
  EXPECT_EQ(store->DurableWatermark("robot-a"), 40u);
  EXPECT_EQ(store->DurableWatermark("robot-b"), 25u);
  EXPECT_EQ(store->DurableWatermark("robot-c"), 0u);
  // Interning again returns the stored index.
  StatusOr<slam::TagIndex> again = store->InternTag(store->Tags().epc(7));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 7u);
}

TEST(FingerprintStoreTest, DuplicatesAreReportedAndNotStoredTwice) {
  TempDir dir;
  {
    auto store = OpenOrDie(dir.path());
    InternTags(*store, kTags);
    WriteRobot(*store, "r", 10);
    for (uint64_t seq = 1; seq <= 10; ++seq) {
      StatusOr<PutOutcome> put = seq % 2 ? store->PutOdometry(seq, OdometryFor("r", seq))
                                         : store->PutInquiry(seq, InquiryFor("r", seq, kTags));
      ASSERT_TRUE(put.ok());
      EXPECT_EQ(*put, PutOutcome::kDuplicate) << seq;
    }
    // A resend of a different message kind with a stored seq is a duplicate too: one seq space.
    StatusOr<PutOutcome> cross = store->PutOdometry(4, OdometryFor("r", 4));
    ASSERT_TRUE(cross.ok());
    EXPECT_EQ(*cross, PutOutcome::kDuplicate);
    const slam::CombinedFingerprint c =
        CombinedOf({FingerprintFor("r", 6, kTags), FingerprintFor("r", 8, kTags)}, 6, 8);
    StatusOr<PutOutcome> dc = store->PutCombined("r", c);
    ASSERT_TRUE(dc.ok());
    EXPECT_EQ(*dc, PutOutcome::kDuplicate);
    ASSERT_TRUE(store->Close().ok());
  }
  auto store = OpenOrDie(dir.path());
  EXPECT_EQ(store->recovery_report().duplicate_records, 0u);
  ExpectRobot(*store, "r", 10);
  StatusOr<PutOutcome> put = store->PutInquiry(2, InquiryFor("r", 2, kTags));
  ASSERT_TRUE(put.ok());
  EXPECT_EQ(*put, PutOutcome::kDuplicate);
}

TEST(FingerprintStoreTest, WatermarkIsTheDurableContiguousPrefix) {
  TempDir dir;
  auto store = OpenOrDie(dir.path());
  InternTags(*store, kTags);
  for (uint64_t seq : {1, 2, 4, 5})
    ASSERT_TRUE(store->PutOdometry(seq, OdometryFor("r", seq)).ok());
  EXPECT_EQ(store->DurableWatermark("r"), 0u) << "nothing is durable before a sync";
  ASSERT_TRUE(store->Sync().ok());
  EXPECT_EQ(store->DurableWatermark("r"), 2u) << "3 is missing, so 4 and 5 are not acknowledged";
  ASSERT_TRUE(store->PutOdometry(3, OdometryFor("r", 3)).ok());
  EXPECT_EQ(store->DurableWatermark("r"), 2u);
  ASSERT_TRUE(store->Sync().ok());
  EXPECT_EQ(store->DurableWatermark("r"), 5u);
  EXPECT_EQ(store->DurableWatermarks(), (std::vector<RobotWatermark>{{"r", 5}}));
}

TEST(FingerprintStoreTest, BackgroundGroupCommitAdvancesWatermarksAndNotifies) {
  TempDir dir;
  std::mutex mu;
  std::map<std::string, std::vector<uint64_t>> notified;
  StoreOptions o;
  o.sync_interval_s = 0.002;
  o.on_durable = [&](const std::vector<RobotWatermark>& w) {
    std::lock_guard<std::mutex> lock(mu);
    for (const RobotWatermark& r : w) notified[r.robot].push_back(r.seq);
  };
  auto store = OpenOrDie(dir.path(), o);
  InternTags(*store, kTags);
  // Six batches; no explicit Sync: only the background thread can make each batch durable.
  for (uint64_t batch = 1; batch <= 6; ++batch) {
    for (uint64_t seq = 50 * batch - 49; seq <= 50 * batch; ++seq) {
      ASSERT_TRUE(store->PutInquiry(seq, InquiryFor("r", seq, kTags)).ok());
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (store->DurableWatermark("r") < 50 * batch &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(store->DurableWatermark("r"), 50 * batch);
  }
  ASSERT_TRUE(store->Close().ok());
  std::lock_guard<std::mutex> lock(mu);
  const std::vector<uint64_t>& seen = notified["r"];
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 300u);
  EXPECT_GE(seen.size(), 6u) << "one notification per batch at least";
  EXPECT_GE(store->Stats().syncs, 6u);
}

// Snapshot and segment numbers present, ascending.
struct DbListing {
  std::vector<uint64_t> snapshots;
  std::vector<uint64_t> segments;
};
DbListing ListDb(const std::string& dir) {
  StatusOr<std::vector<std::string>> names = ListFiles(dir);
  EXPECT_TRUE(names.ok());
  DbListing l;
  for (const std::string& n : names.ok() ? *names : std::vector<std::string>{}) {
    const DbFileName f = ParseDbFileName(n);
    if (f.type == DbFileType::kSnapshot) l.snapshots.push_back(f.number);
    if (f.type == DbFileType::kWalSegment) l.segments.push_back(f.number);
  }
  return l;
}

// Retention keeps the previous snapshot and the segments after it: what recovery falls back to
// when the newest snapshot does not load.
TEST(FingerprintStoreTest, SnapshotsKeepThePreviousOneAndRecover) {
  TempDir dir;
  StoreOptions o = ManualSync();
  o.segment_bytes = 512;  // Many small segments.
  {
    auto store = OpenOrDie(dir.path(), o);
    InternTags(*store, kTags);
    for (uint64_t n = 10; n <= 60; n += 10) {
      for (uint64_t seq = n - 9; seq <= n; ++seq) {
        ASSERT_TRUE(store->PutInquiry(seq, InquiryFor("a", seq, kTags)).ok());
      }
      ASSERT_TRUE(store->Sync().ok());
    }
    ASSERT_GT(store->Stats().current_segment, 2u) << "the log should have rotated";
    ASSERT_TRUE(store->Snapshot().ok());
    for (uint64_t seq = 61; seq <= 80; ++seq) {
      ASSERT_TRUE(store->PutInquiry(seq, InquiryFor("a", seq, kTags)).ok());
    }
    ASSERT_TRUE(store->Close().ok());
  }
  const DbListing first = ListDb(dir.path());
  ASSERT_EQ(first.snapshots.size(), 1u);
  const uint64_t snapshot = first.snapshots[0];
  ASSERT_GT(snapshot, 1u);
  ASSERT_FALSE(first.segments.empty());
  EXPECT_EQ(first.segments.front(), 1u) << "no previous snapshot: the whole log stays";
  auto store = OpenOrDie(dir.path(), o);
  EXPECT_EQ(store->recovery_report().snapshot_number, snapshot);
  EXPECT_EQ(store->recovery_report().duplicate_records, 0u);
  std::vector<uint64_t> seqs;
  store->VisitInquiries("a", [&](uint64_t seq, const slam::Inquiry& q) {
    seqs.push_back(seq);
    EXPECT_EQ(q, InquiryFor("a", seq, kTags));
  });
  ASSERT_EQ(seqs.size(), 80u);
  EXPECT_EQ(seqs.back(), 80u);
  EXPECT_EQ(store->DurableWatermark("a"), 80u);
  // A second snapshot on top of the first: what only the first covered goes, the first stays.
  ASSERT_TRUE(store->Snapshot().ok());
  ASSERT_TRUE(store->Close().ok());
  const DbListing second = ListDb(dir.path());
  ASSERT_EQ(second.snapshots.size(), 2u);
  EXPECT_EQ(second.snapshots[0], snapshot);
  EXPECT_EQ(second.segments.front(), snapshot) << "segments below the previous snapshot go";
  auto again = OpenOrDie(dir.path(), o);
  EXPECT_EQ(again->recovery_report().snapshot_number, second.snapshots[1]);
  EXPECT_EQ(again->recovery_report().records_replayed, 1u) << "only the snapshot marker";
  EXPECT_EQ(again->Stats().inquiries, 80u);
  // A third: the first snapshot is now covered twice and goes.
  ASSERT_TRUE(again->Snapshot().ok());
  ASSERT_TRUE(again->Close().ok());
  const DbListing third = ListDb(dir.path());
  ASSERT_EQ(third.snapshots.size(), 2u);
  EXPECT_EQ(third.snapshots[0], second.snapshots[1]);
  EXPECT_EQ(third.segments.front(), second.snapshots[1]);
}

TEST(FingerprintStoreTest, AutomaticSnapshotsBoundTheLogToReplay) {
  TempDir dir;
  StoreOptions o;
  o.sync_interval_s = 0.002;
  o.auto_snapshot_wal_bytes = 16 << 10;
  o.segment_bytes = 4 << 10;
  {
    auto store = OpenOrDie(dir.path(), o);
    InternTags(*store, kTags);
    for (uint64_t seq = 1; seq <= 3000; ++seq) {
      ASSERT_TRUE(store->PutInquiry(seq, InquiryFor("a", seq, kTags)).ok());
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (store->Stats().snapshots == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_GT(store->Stats().snapshots, 0u);
    ASSERT_TRUE(store->Close().ok());
  }
  auto store = OpenOrDie(dir.path(), ManualSync());
  EXPECT_GT(store->recovery_report().snapshot_number, 0u);
  EXPECT_LT(store->recovery_report().records_replayed, 3000u) << "the snapshot covers most";
  EXPECT_EQ(store->Stats().inquiries, 3000u);
  EXPECT_EQ(store->DurableWatermark("a"), 3000u);
}

TEST(FingerprintStoreTest, LeftoversOfAnInterruptedSnapshotAreCleanedUp) {
  TempDir dir;
  {
    auto store = OpenOrDie(dir.path());
    InternTags(*store, kTags);
    WriteRobot(*store, "a", 12);
    ASSERT_TRUE(store->Close().ok());
  }
  // A crash while writing snapshot 5 leaves its temporary file.
  {
    StatusOr<FileHandle> f = FileHandle::CreateNew(dir.Sub(TemporaryFileName(SnapshotFileName(5))));
    ASSERT_TRUE(f.ok());
    ASSERT_TRUE(f->Append("partial").ok());
  }
  auto store = OpenOrDie(dir.path());
  ASSERT_EQ(store->recovery_report().warnings.size(), 1u);
  EXPECT_NE(store->recovery_report().warnings[0].find("unfinished snapshot"), std::string::npos);
  ExpectRobot(*store, "a", 12);
}

TEST(FingerprintStoreTest, RejectsInvalidInput) {
  TempDir dir;
  auto store = OpenOrDie(dir.path());
  InternTags(*store, kTags);
  ASSERT_TRUE(store->PutInquiry(2, InquiryFor("r", 2, kTags)).ok());
  auto code = [](const StatusOr<PutOutcome>& s) { return s.status().code(); };
  EXPECT_EQ(code(store->PutInquiry(0, InquiryFor("r", 0, kTags))), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(store->PutInquiry(3, InquiryFor("", 3, kTags))), StatusCode::kInvalidArgument);
  slam::Inquiry unknown_tag = InquiryFor("r", 4, kTags);
  unknown_tag.fingerprint.antennas[0].push_back({kTags + 5, 1});
  EXPECT_EQ(code(store->PutInquiry(4, unknown_tag)), StatusCode::kInvalidArgument);
  slam::Inquiry unsorted = InquiryFor("r", 4, kTags);
  unsorted.fingerprint.antennas[1] = {{5, 1}, {3, 1}};
  EXPECT_EQ(code(store->PutInquiry(4, unsorted)), StatusCode::kInvalidArgument);
  slam::Inquiry three = InquiryFor("r", 4, kTags);
  three.fingerprint.antennas.push_back({{1, 1}});
  EXPECT_EQ(code(store->PutInquiry(4, three)), StatusCode::kInvalidArgument);
  slam::Inquiry nan_stamp = InquiryFor("r", 4, kTags);
  nan_stamp.stamp_s = std::nan("");
  EXPECT_EQ(code(store->PutInquiry(4, nan_stamp)), StatusCode::kInvalidArgument);

  ASSERT_TRUE(store->PutInquiry(4, InquiryFor("r", 4, kTags)).ok());
  const slam::CombinedFingerprint good =
      CombinedOf({FingerprintFor("r", 2, kTags), FingerprintFor("r", 4, kTags)}, 2, 4);
  // A window member that is not stored.
  const slam::CombinedFingerprint missing =
      CombinedOf({FingerprintFor("r", 2, kTags), FingerprintFor("r", 6, kTags)}, 2, 6);
  EXPECT_EQ(code(store->PutCombined("r", missing)), StatusCode::kInvalidArgument);
  const uint64_t gap[] = {2, 6};
  EXPECT_EQ(code(store->PutCombined("r", missing, gap)), StatusCode::kInvalidArgument);
  // Sums that lack a tag one of the window's inquiries saw.
  slam::CombinedFingerprint lacking = good;
  lacking.antennas[0].sums.erase(lacking.antennas[0].sums.begin());
  slam::UpdateSumScalars(lacking.antennas[0]);
  EXPECT_EQ(code(store->PutCombined("r", lacking)), StatusCode::kInvalidArgument);
  slam::CombinedFingerprint bad_norm = good;
  bad_norm.antennas[1].squared_norm += 1.0;
  EXPECT_EQ(code(store->PutCombined("r", bad_norm)), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(store->PutCombined("nobody", good)), StatusCode::kInvalidArgument);
  StatusOr<PutOutcome> ok = store->PutCombined("r", good);
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_EQ(*ok, PutOutcome::kInserted);
  // Nothing invalid reached the log.
  ASSERT_TRUE(store->Close().ok());
  auto reopened = OpenOrDie(dir.path());
  EXPECT_EQ(reopened->Stats().inquiries, 2u);
  EXPECT_EQ(reopened->Stats().combined, 1u);
  EXPECT_EQ(reopened->GetCombined("r", 4), good);
}

TEST(FingerprintStoreTest, ASecondOpenOfTheSameDirectoryFails) {
  TempDir dir;
  auto store = OpenOrDie(dir.path());
  StatusOr<std::unique_ptr<FingerprintStore>> second = FingerprintStore::Open(dir.path());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), StatusCode::kFailedPrecondition);
}

TEST(FingerprintStoreTest, RejectsBadOptions) {
  TempDir dir;
  StoreOptions o;
  o.sync_interval_s = -0.001;
  EXPECT_EQ(FingerprintStore::Open(dir.path(), o).status().code(), StatusCode::kInvalidArgument);
  o = StoreOptions{};
  o.segment_bytes = 0;
  EXPECT_EQ(FingerprintStore::Open(dir.path(), o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace tagfleet::db
