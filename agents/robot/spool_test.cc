#include "agents/robot/spool.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "agents/robot/spool_record.h"

namespace tagfleet::agent {
namespace {

namespace fs = std::filesystem;

class SpoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tagfleet-spool-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    epc_ = tags_.Intern(*slam::Epc::Parse("E2000000000000000000ABCD"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  SpoolOptions Options(uint64_t segment_bytes = 4u << 20) const {
    return SpoolOptions{dir_, "r1", segment_bytes};
  }
  OutboxMessage Message(uint64_t seq) const {
    if (seq % 3 == 0) {
      transport::InquiryMsg q;
      q.seq = seq;
      q.antenna_names = {"left", "right"};
      q.inquiry.robot = "r1";
      q.inquiry.stamp_s = 0.5 * seq;
      q.inquiry.fingerprint.antennas = {{{epc_, static_cast<uint32_t>(seq)}}, {}};
      return q;
    }
    return transport::OdometryMsg{"r1", seq, 0.5 * seq, slam::Pose2(seq, -1.0 * seq, 0.01)};
  }
  std::unique_ptr<Spool> Open(SpoolRecovery& r, uint64_t segment_bytes = 4u << 20) {
    auto spool = Spool::Open(Options(segment_bytes), tags_, &r);
    EXPECT_TRUE(spool.ok()) << spool.status().ToString();
    return spool.ok() ? std::move(*spool) : nullptr;
  }
  void Write(Spool& spool, uint64_t from, uint64_t to) {
    for (uint64_t s = from; s <= to; ++s) spool.Append(Message(s), tags_);
    ASSERT_TRUE(spool.Sync().ok());
  }
  fs::path OnlySegment() const {
    fs::path found;
    for (const auto& e : fs::directory_iterator(dir_)) found = e.path();
    return found;
  }

  fs::path dir_;
  slam::TagDictionary tags_;
  slam::TagIndex epc_ = 0;
};

TEST_F(SpoolTest, RestartKeepsSeqAndUnacknowledgedMessages) {
  {
    SpoolRecovery r;
    auto spool = Open(r);
    ASSERT_NE(spool, nullptr);
    EXPECT_EQ(r.last_seq, 0u);
    Write(*spool, 1, 10);
    EXPECT_EQ(spool->durable_seq(), 10u);
    ASSERT_TRUE(spool->Acknowledge(4).ok());
    Write(*spool, 11, 12);  // the ack record goes out with this batch
  }
  SpoolRecovery r;
  auto spool = Open(r);
  ASSERT_NE(spool, nullptr);
  EXPECT_EQ(r.last_seq, 12u);
  EXPECT_EQ(r.watermark, 4u);
  ASSERT_EQ(r.unacknowledged.size(), 8u);
  for (size_t i = 0; i < r.unacknowledged.size(); ++i) {
    EXPECT_EQ(SeqOf(r.unacknowledged[i]), 5 + i);
  }
  // Decoded exactly as written, EPCs included.
  const auto& q = std::get<transport::InquiryMsg>(r.unacknowledged[1]);  // seq 6
  EXPECT_EQ(q, std::get<transport::InquiryMsg>(Message(6)));
  const auto& o = std::get<transport::OdometryMsg>(r.unacknowledged[0]);  // seq 5
  EXPECT_EQ(o.pose.x_m, 5.0);
  EXPECT_EQ(o.robot, "r1");
  // Numbering continues.
  Write(*spool, 13, 13);
  spool.reset();
  SpoolRecovery again;
  spool = Open(again);
  EXPECT_EQ(again.last_seq, 13u);
}

TEST_F(SpoolTest, EmptyAfterEverythingAcknowledgedStillKnowsTheLastSeq) {
  {
    SpoolRecovery r;
    auto spool = Open(r, /*segment_bytes=*/200);
    Write(*spool, 1, 30);
    ASSERT_TRUE(spool->Acknowledge(30).ok());
    Write(*spool, 31, 31);
    ASSERT_TRUE(spool->Acknowledge(31).ok());
  }
  SpoolRecovery r;
  auto spool = Open(r, 200);
  EXPECT_EQ(r.last_seq, 31u);
  EXPECT_TRUE(r.unacknowledged.empty());
}

TEST_F(SpoolTest, TrimsAcknowledgedSegments) {
  SpoolRecovery r;
  auto spool = Open(r, /*segment_bytes=*/400);
  for (uint64_t s = 1; s <= 200; s += 5) Write(*spool, s, s + 4);
  const size_t before = spool->segments();
  EXPECT_GT(before, 10u);
  const uint64_t bytes_before = spool->bytes();
  ASSERT_TRUE(spool->Acknowledge(190).ok());
  EXPECT_LE(spool->segments(), 3u);
  EXPECT_LT(spool->bytes(), bytes_before / 5);
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, spool->segments());
  spool.reset();
  SpoolRecovery after;
  spool = Open(after, 400);
  EXPECT_EQ(after.last_seq, 200u);
  ASSERT_FALSE(after.unacknowledged.empty());
  EXPECT_EQ(SeqOf(after.unacknowledged.front()), 191u);
  EXPECT_EQ(after.unacknowledged.size(), 10u);
}

TEST_F(SpoolTest, TornTailIsCutWithAWarning) {
  {
    SpoolRecovery r;
    auto spool = Open(r);
    Write(*spool, 1, 5);
  }
  const fs::path seg = OnlySegment();
  const uint64_t size = fs::file_size(seg);
  // Half a record: what a crash during the write leaves.
  fs::resize_file(seg, size - 7);
  SpoolRecovery r;
  auto spool = Open(r);
  ASSERT_NE(spool, nullptr);
  EXPECT_EQ(r.last_seq, 4u);
  EXPECT_GT(r.torn_bytes, 0u);
  EXPECT_EQ(r.unacknowledged.size(), 4u);
  Write(*spool, 5, 6);  // appends after the cut, readable again
  spool.reset();
  SpoolRecovery again;
  spool = Open(again);
  EXPECT_EQ(again.last_seq, 6u);
  EXPECT_EQ(again.torn_bytes, 0u);
}

TEST_F(SpoolTest, DamageInTheMiddleFailsWithFileAndOffset) {
  {
    SpoolRecovery r;
    auto spool = Open(r);
    Write(*spool, 1, 5);
  }
  const fs::path seg = OnlySegment();
  {
    std::fstream f(seg, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(60);  // inside the second or third record, well before the end
    f.put('\x5a');
  }
  auto spool = Spool::Open(Options(), tags_, nullptr);
  ASSERT_FALSE(spool.ok());
  EXPECT_EQ(spool.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(spool.status().message().find(seg.string() + ": offset "), std::string::npos)
      << spool.status().message();
}

TEST_F(SpoolTest, RefusesAnotherRobotsSpool) {
  {
    SpoolRecovery r;
    auto spool = Open(r);
    Write(*spool, 1, 1);
  }
  auto other = Spool::Open(SpoolOptions{dir_, "r2", 4u << 20}, tags_, nullptr);
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(other.status().message().find("belongs to robot \"r1\""), std::string::npos);
}

TEST(SpoolRecordTest, FrameChecksumCoversLengthAndPayload) {
  std::string bytes;
  AppendSpoolAck(42, bytes);
  EXPECT_EQ(ParseSpoolFrame(bytes).status, SpoolFrameStatus::kOk);
  std::string bad = bytes;
  bad[0] ^= 1;  // a length that still fits would read past or short: checksum catches it
  EXPECT_NE(ParseSpoolFrame(bad).status, SpoolFrameStatus::kOk);
  bad = bytes;
  bad.back() ^= 1;
  EXPECT_EQ(ParseSpoolFrame(bad).status, SpoolFrameStatus::kBadChecksum);
  EXPECT_EQ(ParseSpoolFrame(bytes.substr(0, 5)).status, SpoolFrameStatus::kTruncated);
}

}  // namespace
}  // namespace tagfleet::agent
