// The documented outcome of each kind of damage to a database directory (docs/fingerprint-db.md,
// "Corruption outcomes").
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_format.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::InquiryFor;
using testing::InternTags;
using testing::TempDir;

constexpr uint32_t kTags = 20;

StoreOptions ManualSync() {
  StoreOptions o;
  o.sync_interval_s = 0.0;
  return o;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// Segment numbers present, ascending.
std::vector<uint64_t> Segments(const std::string& dir) {
  std::vector<uint64_t> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const DbFileName f = ParseDbFileName(e.path().filename().string());
    if (f.type == DbFileType::kWalSegment) out.push_back(f.number);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Writes inquiries 1..n of robot "r" in `groups` syncs and closes. Returns the path of the
// segment holding them (each open starts a fresh segment, so that is the newest one).
std::string WriteInquiries(const std::string& dir, uint64_t n, StoreOptions o = ManualSync()) {
  auto store = FingerprintStore::Open(dir, o);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  InternTags(**store, kTags);
  for (uint64_t seq = 1; seq <= n; ++seq) {
    EXPECT_TRUE((*store)->PutInquiry(seq, InquiryFor("r", seq, kTags)).ok());
  }
  EXPECT_TRUE((*store)->Close().ok());
  return dir + "/" + WalSegmentFileName(Segments(dir).back());
}

std::vector<uint64_t> StoredSeqs(const FingerprintStore& store) {
  std::vector<uint64_t> seqs;
  store.VisitInquiries("r", [&](uint64_t seq, const slam::Inquiry& q) {
    EXPECT_EQ(q, InquiryFor("r", seq, kTags));
    seqs.push_back(seq);
  });
  return seqs;
}

// Offsets of the frames in a segment file.
std::vector<size_t> FrameOffsets(const std::string& bytes) {
  std::vector<size_t> offsets;
  size_t o = kFileHeaderBytes;
  while (o < bytes.size()) {
    const FrameView v = ParseFrame(std::string_view(bytes).substr(o));
    if (v.status != FrameStatus::kOk) break;
    offsets.push_back(o);
    o += v.frame_bytes;
  }
  return offsets;
}

TEST(StoreCorruptionTest, TornTailIsCutWithAWarningAndEarlierRecordsSurvive) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 30);
  const std::string bytes = ReadAll(segment);
  const std::vector<size_t> frames = FrameOffsets(bytes);
  const size_t last = frames.back();
  // Cut inside the last record's payload.
  ASSERT_TRUE(TruncateFile(segment, last + (bytes.size() - last) / 2).ok());
  {
    auto store = FingerprintStore::Open(dir.path(), ManualSync());
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    const RecoveryReport& report = (*store)->recovery_report();
    EXPECT_TRUE(report.torn_tail_cut);
    EXPECT_EQ(report.torn_tail_file, segment);
    EXPECT_EQ(report.torn_tail_offset, last);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("torn tail"), std::string::npos);
    std::vector<uint64_t> want(29);
    std::iota(want.begin(), want.end(), 1);
    EXPECT_EQ(StoredSeqs(**store), want);
    EXPECT_EQ((*store)->DurableWatermark("r"), 29u);
    // The store accepts writes, including the lost record when the robot resends it.
    StatusOr<PutOutcome> put = (*store)->PutInquiry(30, InquiryFor("r", 30, kTags));
    ASSERT_TRUE(put.ok());
    EXPECT_EQ(*put, PutOutcome::kInserted);
    ASSERT_TRUE((*store)->Sync().ok());
    EXPECT_EQ((*store)->DurableWatermark("r"), 30u);
  }
  EXPECT_EQ(*FileSize(segment), last) << "the torn bytes are gone from disk";
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_FALSE((*store)->recovery_report().torn_tail_cut);
  EXPECT_EQ(StoredSeqs(**store).size(), 30u);
}

TEST(StoreCorruptionTest, TornFrameHeaderAtTheTailIsCutToo) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 10);
  const std::string bytes = ReadAll(segment);
  const size_t last = FrameOffsets(bytes).back();
  ASSERT_TRUE(TruncateFile(segment, last + 5).ok());  // Inside the 12-byte frame header.
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_TRUE((*store)->recovery_report().torn_tail_cut);
  EXPECT_EQ(StoredSeqs(**store).size(), 9u);
}

// A zero-filled tail is what a file system leaves for an extension whose data never reached the
// disk: never completed, cut like a torn write.
TEST(StoreCorruptionTest, ZeroFilledTailIsCut) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 10);
  WriteAll(segment, ReadAll(segment) + std::string(100, '\0'));
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_TRUE((*store)->recovery_report().torn_tail_cut);
  EXPECT_EQ(StoredSeqs(**store).size(), 10u);
}

// A last record that is all there but fails its checksum was damaged after it was written, and
// may have been synced and acknowledged: reported, and cut only when the operator asks.
TEST(StoreCorruptionTest, ACompleteButDamagedLastRecordIsDataLossUntilTheOperatorDropsIt) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 30);
  std::string bytes = ReadAll(segment);
  const size_t last = FrameOffsets(bytes).back();
  bytes[bytes.size() - 2] = static_cast<char>(bytes[bytes.size() - 2] ^ 0x40);
  WriteAll(segment, bytes);
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find(segment), std::string::npos);
  EXPECT_NE(store.status().message().find("at offset " + std::to_string(last)), std::string::npos)
      << store.status().message();
  EXPECT_NE(store.status().message().find("--drop-damaged-tail"), std::string::npos);
  StoreOptions drop = ManualSync();
  drop.drop_damaged_tail = true;
  store = FingerprintStore::Open(dir.path(), drop);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_TRUE((*store)->recovery_report().torn_tail_cut);
  EXPECT_EQ(StoredSeqs(**store).size(), 29u);
}

TEST(StoreCorruptionTest, FlippedByteMidFileIsDataLossNamingFileAndOffset) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 30);
  std::string bytes = ReadAll(segment);
  const std::vector<size_t> frames = FrameOffsets(bytes);
  const size_t victim = frames[frames.size() / 2];
  bytes[victim + kFrameHeaderBytes + 3] ^= 0x10;
  WriteAll(segment, bytes);
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find(segment), std::string::npos) << store.status().message();
  EXPECT_NE(store.status().message().find("at offset " + std::to_string(victim)), std::string::npos)
      << store.status().message();
  // Opening does not repair anything: the same error again.
  EXPECT_EQ(FingerprintStore::Open(dir.path(), ManualSync()).status().message(),
            store.status().message());
}

TEST(StoreCorruptionTest, DamageToTheLastRecordOfAnOlderSegmentIsDataLoss) {
  TempDir dir;
  const std::string first = WriteInquiries(dir.path(), 10);
  {
    auto store = FingerprintStore::Open(dir.path(), ManualSync());
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE((*store)->PutInquiry(11, InquiryFor("r", 11, kTags)).ok());
  }
  const std::string bytes = ReadAll(first);
  ASSERT_TRUE(TruncateFile(first, bytes.size() - 3).ok());
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find(first), std::string::npos) << store.status().message();
}

TEST(StoreCorruptionTest, NewestSegmentWithTruncatedHeaderIsRemovedWithAWarning) {
  TempDir dir;
  WriteInquiries(dir.path(), 10);
  const uint64_t next = Segments(dir.path()).back() + 1;
  const std::string header = EncodeFileHeader({kFormatVersion, FileKind::kWalSegment, next});
  for (size_t len : {size_t{0}, size_t{10}, kFileHeaderBytes - 1}) {
    WriteAll(dir.Sub(WalSegmentFileName(next)), header.substr(0, len));
    auto store = FingerprintStore::Open(dir.path(), ManualSync());
    ASSERT_TRUE(store.ok()) << len << ": " << store.status().ToString();
    ASSERT_EQ((*store)->recovery_report().warnings.size(), 1u);
    EXPECT_NE((*store)->recovery_report().warnings[0].find("removed"), std::string::npos);
    EXPECT_EQ(StoredSeqs(**store).size(), 10u);
    StatusOr<PutOutcome> put = (*store)->PutInquiry(11 + len, InquiryFor("r", 11 + len, kTags));
    ASSERT_TRUE(put.ok());
    // The removed number is reused for the new segment, so numbering stays gap-free.
    EXPECT_EQ((*store)->Stats().current_segment, next);
    ASSERT_TRUE((*store)->Close().ok());
    ASSERT_TRUE(RemoveFile(dir.Sub(WalSegmentFileName(next))).ok());
  }
}

TEST(StoreCorruptionTest, TruncatedHeaderAnywhereElseIsDataLoss) {
  TempDir dir;
  const std::string first = WriteInquiries(dir.path(), 10);
  WriteInquiries(dir.path(), 0);  // A second, newer segment.
  ASSERT_TRUE(TruncateFile(first, 20).ok());
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find("truncated header"), std::string::npos)
      << store.status().message();
  EXPECT_NE(store.status().message().find(first), std::string::npos);

  // A short newest segment whose bytes are not a header prefix is not a crash leftover either.
  TempDir other;
  WriteInquiries(other.path(), 3);
  const uint64_t next = Segments(other.path()).back() + 1;
  WriteAll(other.Sub(WalSegmentFileName(next)), "garbage");
  auto garbage = FingerprintStore::Open(other.path(), ManualSync());
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.status().code(), StatusCode::kDataLoss);
}

TEST(StoreCorruptionTest, FutureFormatVersionIsRefusedWithAClearMessage) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 5);
  std::string bytes = ReadAll(segment);
  PutFixed32(kFormatVersion + 1, bytes.data() + 8);
  WriteAll(segment, bytes);
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  const std::string want = "written by a newer tagfleet (format " +
                           std::to_string(kFormatVersion + 1) + " > " +
                           std::to_string(kFormatVersion) + ")";
  EXPECT_NE(store.status().message().find(want), std::string::npos) << store.status().message();
  EXPECT_NE(store.status().message().find(segment), std::string::npos);
}

// With nothing to fall back to (no older snapshot, the log below it gone, as a store written
// before the previous snapshot was kept leaves it); snapshot_fallback_test.cc has the fallback.
TEST(StoreCorruptionTest, SnapshotDamageWithoutFallbackIsDataLossAndAFutureSnapshotIsRefused) {
  TempDir dir;
  {
    auto store = FingerprintStore::Open(dir.path(), ManualSync());
    ASSERT_TRUE(store.ok());
    InternTags(**store, kTags);
    for (uint64_t seq = 1; seq <= 20; ++seq) {
      ASSERT_TRUE((*store)->PutInquiry(seq, InquiryFor("r", seq, kTags)).ok());
    }
    ASSERT_TRUE((*store)->Snapshot().ok());
  }
  std::string snapshot;
  uint64_t snapshot_number = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const DbFileName f = ParseDbFileName(e.path().filename().string());
    if (f.type == DbFileType::kSnapshot) {
      snapshot = e.path().string();
      snapshot_number = f.number;
    }
  }
  ASSERT_FALSE(snapshot.empty());
  for (uint64_t s : Segments(dir.path())) {
    if (s < snapshot_number) {
      ASSERT_TRUE(RemoveFile(dir.Sub(WalSegmentFileName(s))).ok());
    }
  }
  const std::string good = ReadAll(snapshot);

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x01;
  WriteAll(snapshot, flipped);
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find(snapshot), std::string::npos) << store.status().message();
  EXPECT_NE(store.status().message().find("offset"), std::string::npos);

  // A snapshot is never torn (it is renamed into place complete), so a cut one is DataLoss too.
  WriteAll(snapshot, good.substr(0, good.size() - 4));
  store = FingerprintStore::Open(dir.path(), ManualSync());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);

  std::string future = good;
  PutFixed32(kFormatVersion + 7, future.data() + 8);
  WriteAll(snapshot, future);
  store = FingerprintStore::Open(dir.path(), ManualSync());
  EXPECT_EQ(store.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(store.status().message().find("written by a newer tagfleet"), std::string::npos);

  WriteAll(snapshot, good);
  store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_EQ(StoredSeqs(**store).size(), 20u);
}

// Stores written before format 2 (no split posting lists) open as they are.
TEST(StoreCorruptionTest, FilesOfFormatVersionOneStillOpen) {
  TempDir dir;
  {
    auto store = FingerprintStore::Open(dir.path(), ManualSync());
    ASSERT_TRUE(store.ok());
    InternTags(**store, kTags);
    for (uint64_t seq = 1; seq <= 20; ++seq) {
      ASSERT_TRUE((*store)->PutInquiry(seq, InquiryFor("r", seq, kTags)).ok());
    }
    ASSERT_TRUE((*store)->Snapshot().ok());
    for (uint64_t seq = 21; seq <= 30; ++seq) {
      ASSERT_TRUE((*store)->PutInquiry(seq, InquiryFor("r", seq, kTags)).ok());
    }
    ASSERT_TRUE((*store)->Close().ok());
  }
  int rewritten = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const DbFileType type = ParseDbFileName(e.path().filename().string()).type;
    if (type != DbFileType::kWalSegment && type != DbFileType::kSnapshot) continue;
    std::string bytes = ReadAll(e.path().string());
    StatusOr<FileHeader> h = DecodeFileHeader(
        bytes, type == DbFileType::kSnapshot ? FileKind::kSnapshot : FileKind::kWalSegment,
        e.path().string());
    ASSERT_TRUE(h.ok());
    h->format_version = 1;
    WriteAll(e.path().string(), EncodeFileHeader(*h) + bytes.substr(kFileHeaderBytes));
    ++rewritten;
  }
  ASSERT_GE(rewritten, 3);
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_GT((*store)->recovery_report().snapshot_number, 0u);
  EXPECT_EQ(StoredSeqs(**store).size(), 30u);
}

TEST(StoreCorruptionTest, AMissingSegmentIsDataLoss) {
  TempDir dir;
  WriteInquiries(dir.path(), 4);
  WriteInquiries(dir.path(), 0);
  WriteInquiries(dir.path(), 0);
  const std::vector<uint64_t> segments = Segments(dir.path());
  ASSERT_EQ(segments.size(), 3u);
  ASSERT_TRUE(RemoveFile(dir.Sub(WalSegmentFileName(segments[1]))).ok());
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find("missing"), std::string::npos);
  EXPECT_NE(store.status().message().find(WalSegmentFileName(segments[1])), std::string::npos);
}

TEST(StoreCorruptionTest, AFileThatIsNotOursIsDataLoss) {
  TempDir dir;
  const std::string segment = WriteInquiries(dir.path(), 3);
  WriteAll(segment, std::string(200, 'z'));
  auto store = FingerprintStore::Open(dir.path(), ManualSync());
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(store.status().message().find("not a tagfleet"), std::string::npos);
}

}  // namespace
}  // namespace tagfleet::db
