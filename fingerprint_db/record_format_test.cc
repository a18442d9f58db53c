#include "fingerprint_db/record_format.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace tagfleet::db {
namespace {

TEST(RecordFormatTest, HeaderRoundTripsAndHasDocumentedLayout) {
  const std::string bytes = EncodeFileHeader({kFormatVersion, FileKind::kSnapshot, 42});
  ASSERT_EQ(bytes.size(), kFileHeaderBytes);
  EXPECT_EQ(bytes.substr(0, 8), "TFLEETDB");
  EXPECT_EQ(GetFixed32(bytes.data() + 8), kFormatVersion);
  EXPECT_EQ(GetFixed32(bytes.data() + 12), 2u);
  EXPECT_EQ(GetFixed64(bytes.data() + 16), 42u);
  StatusOr<FileHeader> h = DecodeFileHeader(bytes, FileKind::kSnapshot, "f");
  ASSERT_TRUE(h.ok()) << h.status().ToString();
  EXPECT_EQ(h->file_number, 42u);
  EXPECT_EQ(h->kind, FileKind::kSnapshot);
}

TEST(RecordFormatTest, HeaderErrorsSayWhatIsWrong) {
  const std::string good = EncodeFileHeader({kFormatVersion, FileKind::kWalSegment, 1});

  StatusOr<FileHeader> r = DecodeFileHeader(good.substr(0, 10), FileKind::kWalSegment, "seg");
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("truncated header"), std::string::npos);

  std::string bad_magic = good;
  bad_magic[0] = 'X';
  r = DecodeFileHeader(bad_magic, FileKind::kWalSegment, "seg");
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("not a tagfleet"), std::string::npos);

  std::string future = good;
  PutFixed32(kFormatVersion + 1, future.data() + 8);  // The CRC is now wrong too, deliberately.
  r = DecodeFileHeader(future, FileKind::kWalSegment, "seg");
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("written by a newer tagfleet (format " +
                                      std::to_string(kFormatVersion + 1) + " > " +
                                      std::to_string(kFormatVersion) + ")"),
            std::string::npos)
      << r.status().message();

  std::string flipped = good;
  flipped[20] ^= 1;
  r = DecodeFileHeader(flipped, FileKind::kWalSegment, "seg");
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(r.status().message().find("checksum"), std::string::npos);

  r = DecodeFileHeader(good, FileKind::kSnapshot, "seg");
  EXPECT_EQ(r.status().code(), StatusCode::kDataLoss);
}

TEST(RecordFormatTest, PlausibleHeaderPrefix) {
  const std::string good = EncodeFileHeader({kFormatVersion, FileKind::kWalSegment, 1});
  EXPECT_TRUE(IsPlausibleHeaderPrefix(""));
  EXPECT_TRUE(IsPlausibleHeaderPrefix(std::string_view()));  // An empty mapped file's view.
  EXPECT_TRUE(IsPlausibleHeaderPrefix(good.substr(0, 5)));
  EXPECT_TRUE(IsPlausibleHeaderPrefix(good.substr(0, 31)));
  EXPECT_FALSE(IsPlausibleHeaderPrefix(good));
  EXPECT_FALSE(IsPlausibleHeaderPrefix("TFLX"));
}

TEST(RecordFormatTest, FrameRoundTripAndEachDamageKind) {
  std::string stream;
  ASSERT_TRUE(AppendFrame("hello", stream).ok());
  ASSERT_EQ(stream.size(), kFrameHeaderBytes + 5);
  FrameView v = ParseFrame(stream);
  ASSERT_EQ(v.status, FrameStatus::kOk);
  EXPECT_EQ(v.payload, "hello");
  EXPECT_EQ(v.frame_bytes, stream.size());

  EXPECT_EQ(ParseFrame(stream.substr(0, 7)).status, FrameStatus::kTruncatedHeader);
  EXPECT_EQ(ParseFrame(stream.substr(0, 14)).status, FrameStatus::kTruncatedPayload);
  std::string bad_len = stream;
  bad_len[0] ^= 0x40;
  EXPECT_EQ(ParseFrame(bad_len).status, FrameStatus::kBadHeader);
  std::string bad_payload = stream;
  bad_payload[kFrameHeaderBytes + 2] ^= 1;
  EXPECT_EQ(ParseFrame(bad_payload).status, FrameStatus::kBadPayload);
  // A zero-filled region (what some file systems leave after a crash) is never a valid frame.
  EXPECT_EQ(ParseFrame(std::string(64, '\0')).status, FrameStatus::kBadHeader);
}

}  // namespace
}  // namespace tagfleet::db

namespace tagfleet::db {
namespace {

TEST(RecordFormatTest, OversizedAndEmptyPayloadsAreRefusedInEveryBuild) {
  std::string stream = "prefix";
  const std::string big(size_t{kMaxPayloadBytes} + 1, 'x');
  const Status s = AppendFrame(big, stream);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("record of " + std::to_string(big.size()) + " bytes"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(AppendFrame("", stream).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(stream, "prefix");
  // The largest allowed payload still frames and parses.
  const std::string max(kMaxPayloadBytes, 'y');
  ASSERT_TRUE(AppendFrame(max, stream).ok());
  EXPECT_EQ(ParseFrame(std::string_view(stream).substr(6)).status, FrameStatus::kOk);
}

}  // namespace
}  // namespace tagfleet::db
