#include "fingerprint_db/record_file_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fingerprint_db/record_format.h"

namespace tagfleet::db {
namespace {

struct TestFile {
  std::string bytes;
  std::vector<size_t> frame_offsets;
};

TestFile MakeFile(int num_records) {
  TestFile f;
  f.bytes = EncodeFileHeader({kFormatVersion, FileKind::kWalSegment, 1});
  for (int i = 0; i < num_records; ++i) {
    f.frame_offsets.push_back(f.bytes.size());
    EXPECT_TRUE(
        AppendFrame("record number " + std::to_string(i) + std::string(i % 13, 'x'), f.bytes).ok());
  }
  return f;
}

StatusOr<RecordFileScan> Scan(const std::string& bytes, bool tail, std::vector<std::string>* seen) {
  return ScanRecordBytes(bytes, "wal-1.log", FileKind::kWalSegment, tail,
                         [seen](std::string_view payload, uint64_t) {
                           if (seen) seen->emplace_back(payload);
                           return Status::Ok();
                         });
}

TEST(RecordFileReaderTest, ReadsEveryRecord) {
  const TestFile f = MakeFile(20);
  std::vector<std::string> seen;
  StatusOr<RecordFileScan> scan = Scan(f.bytes, false, &seen);
  ASSERT_TRUE(scan.ok()) << scan.status().ToString();
  EXPECT_EQ(scan->records, 20u);
  EXPECT_EQ(scan->valid_end, f.bytes.size());
  EXPECT_FALSE(scan->torn_tail);
  EXPECT_EQ(seen[7], "record number 7xxxxxxx");
}

// Every cut inside the last frame is a torn tail in the newest segment and corruption elsewhere.
TEST(RecordFileReaderTest, EveryTruncationOfTheLastRecordIsATornTail) {
  const TestFile f = MakeFile(10);
  const size_t last = f.frame_offsets.back();
  for (size_t cut = last + 1; cut < f.bytes.size(); ++cut) {
    std::vector<std::string> seen;
    StatusOr<RecordFileScan> scan = Scan(f.bytes.substr(0, cut), true, &seen);
    ASSERT_TRUE(scan.ok()) << cut << ": " << scan.status().ToString();
    EXPECT_TRUE(scan->torn_tail);
    EXPECT_EQ(scan->valid_end, last);
    EXPECT_EQ(seen.size(), 9u);
    EXPECT_FALSE(Scan(f.bytes.substr(0, cut), false, nullptr).ok());
  }
}

// Flipping any single byte of a frame that has intact frames after it is corruption, reported at
// that frame's offset, whether the damage hits the length, a checksum or the payload.
TEST(RecordFileReaderTest, EveryFlippedByteMidFileIsDataLossAtItsFrame) {
  const TestFile f = MakeFile(10);
  const size_t begin = f.frame_offsets[4];
  const size_t end = f.frame_offsets[5];
  for (size_t pos = begin; pos < end; ++pos) {
    std::string bytes = f.bytes;
    bytes[pos] = static_cast<char>(bytes[pos] ^ 0x5A);
    StatusOr<RecordFileScan> scan = Scan(bytes, true, nullptr);
    ASSERT_FALSE(scan.ok()) << pos;
    EXPECT_EQ(scan.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(scan.status().message().find("wal-1.log"), std::string::npos);
    EXPECT_NE(scan.status().message().find("at offset " + std::to_string(begin)), std::string::npos)
        << scan.status().message();
  }
}

TEST(RecordFileReaderTest, VisitorErrorNamesFileAndOffset) {
  const TestFile f = MakeFile(3);
  StatusOr<RecordFileScan> scan = ScanRecordBytes(
      f.bytes, "wal-1.log", FileKind::kWalSegment, true, [](std::string_view, uint64_t offset) {
        return offset > kFileHeaderBytes ? DataLossError("unparsable") : Status::Ok();
      });
  ASSERT_FALSE(scan.ok());
  EXPECT_NE(scan.status().message().find("wal-1.log: record at offset " +
                                         std::to_string(f.frame_offsets[1]) + ": unparsable"),
            std::string::npos)
      << scan.status().message();
}

}  // namespace
}  // namespace tagfleet::db
