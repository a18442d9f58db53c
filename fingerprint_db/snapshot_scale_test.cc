// A store at the scale where whole posting lists outgrow a record: 10 robots x 14 000 inquiries,
// each reading the same 256 tags, so every posting list holds 140 000 postings (about 280 KB) and
// 256 of them together exceed the 64 MiB record limit. The snapshot must still reopen with every
// acknowledged message.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::InternTags;
using testing::TempDir;

constexpr int kRobots = 10;
constexpr uint64_t kInquiriesPerRobot = 14000;
constexpr uint32_t kTags = 256;

std::string RobotId(int r) { return "r" + std::to_string(r); }

uint32_t CountFor(int robot, uint64_t seq, uint32_t tag) {
  return 1 + static_cast<uint32_t>((seq * 31 + tag * 7 + static_cast<uint64_t>(robot)) % 4);
}

slam::Inquiry InquiryAt(int robot, uint64_t seq) {
  slam::Inquiry q;
  q.robot = RobotId(robot);
  q.stamp_s = 0.1 * static_cast<double>(seq);
  q.fingerprint.antennas.resize(1);
  for (uint32_t t = 0; t < kTags; ++t) {
    q.fingerprint.antennas[0].push_back({t, CountFor(robot, seq, t)});
  }
  return q;
}

TEST(SnapshotScaleTest, PostingListsBeyondOneRecordReopenWithEveryMessage) {
  TempDir dir;
  StoreOptions options;
  options.sync_interval_s = 0.0;
  options.auto_snapshot_wal_bytes = 0;
  {
    auto store = FingerprintStore::Open(dir.path(), options);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    InternTags(**store, kTags);
    for (uint64_t seq = 1; seq <= kInquiriesPerRobot; ++seq) {
      for (int r = 0; r < kRobots; ++r) {
        StatusOr<PutOutcome> put = (*store)->PutInquiry(seq, InquiryAt(r, seq));
        ASSERT_TRUE(put.ok()) << put.status().ToString();
      }
    }
    ASSERT_TRUE((*store)->Sync().ok());
    for (int r = 0; r < kRobots; ++r) {
      ASSERT_EQ((*store)->DurableWatermark(RobotId(r)), kInquiriesPerRobot);
    }
    const Status snapshot = (*store)->Snapshot();
    ASSERT_TRUE(snapshot.ok()) << snapshot.ToString();
    ASSERT_TRUE((*store)->Close().ok());
  }

  auto reopened = FingerprintStore::Open(dir.path(), options);
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  FingerprintStore& store = **reopened;
  EXPECT_GT(store.recovery_report().snapshot_number, 0u);
  for (int r = 0; r < kRobots; ++r) {
    EXPECT_EQ(store.DurableWatermark(RobotId(r)), kInquiriesPerRobot);
    uint64_t expected_seq = 1;
    bool same = true;
    store.VisitInquiries(RobotId(r), [&](uint64_t seq, const slam::Inquiry& q) {
      same = same && seq == expected_seq && q.fingerprint.antennas.size() == 1 &&
             q.fingerprint.antennas[0].size() == kTags &&
             q.fingerprint.antennas[0][kTags - 1].count == CountFor(r, seq, kTags - 1);
      ++expected_seq;
    });
    EXPECT_TRUE(same) << "robot " << RobotId(r);
    EXPECT_EQ(expected_seq, kInquiriesPerRobot + 1) << "robot " << RobotId(r);
  }
  // The rebuilt index answers as before: every inquiry is a posting of every tag.
  EXPECT_EQ(store.Stats().inquiries, kRobots * kInquiriesPerRobot);
}

}  // namespace
}  // namespace tagfleet::db
