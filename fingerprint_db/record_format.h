#ifndef TAGFLEET_FINGERPRINT_DB_RECORD_FORMAT_H_
#define TAGFLEET_FINGERPRINT_DB_RECORD_FORMAT_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"

// Byte layout of every fingerprint-database file (docs/fingerprint-db.md, "File format").
// All integers are little-endian.
//
// File header (kFileHeaderBytes = 32):
//   0..7    magic "TFLEETDB"
//   8..11   uint32 format version
//   12..15  uint32 file kind (FileKind)
//   16..23  uint64 file number (WAL segment number, or the snapshot's first uncovered segment)
//   24..27  uint32 reserved, zero
//   28..31  uint32 CRC-32C of bytes 0..27
// Bytes 0..11 keep this meaning in every future version, so an old reader can always tell a newer
// file apart from a corrupt one.
//
// Record frame (kFrameHeaderBytes = 12, then the payload):
//   0..3    uint32 payload length, 1..kMaxPayloadBytes
//   4..7    uint32 CRC-32C of the payload
//   8..11   uint32 CRC-32C of bytes 0..7
//   12..    payload: one serialized tagfleet.db.Record
// The frame header has its own checksum so that a reader can find the next intact frame after a
// damaged one in O(1) per byte; that is how a torn tail is told apart from damage mid-file.
namespace tagfleet::db {

inline constexpr char kMagic[8] = {'T', 'F', 'L', 'E', 'E', 'T', 'D', 'B'};
// Version 2: a snapshot may split one posting list over several PostingChunks
// (PostingChunk.first_list_continued), which a version-1 reader would misread. Readers accept
// every version from kOldestReadableFormatVersion on.
inline constexpr uint32_t kFormatVersion = 2;
inline constexpr uint32_t kOldestReadableFormatVersion = 1;
inline constexpr size_t kFileHeaderBytes = 32;
inline constexpr size_t kFrameHeaderBytes = 12;
inline constexpr uint32_t kMaxPayloadBytes = 64u << 20;

enum class FileKind : uint32_t {
  kWalSegment = 1,
  kSnapshot = 2,
};
const char* FileKindName(FileKind kind);

struct FileHeader {
  uint32_t format_version = kFormatVersion;
  FileKind kind = FileKind::kWalSegment;
  uint64_t file_number = 0;
};

std::string EncodeFileHeader(const FileHeader& header);

// Parses and checks a header. `file` names the file in error messages. Outcomes:
//   fewer than kFileHeaderBytes bytes  -> DataLoss "truncated header"
//   wrong magic                        -> DataLoss "not a tagfleet fingerprint-database file"
//   version > kFormatVersion           -> FailedPrecondition "written by a newer tagfleet
//                                         (format N > M)"; checked before the CRC because a
//                                         newer format may lay out the rest differently
//   bad CRC, unknown kind              -> DataLoss
//   kind != expected_kind              -> DataLoss
[[nodiscard]] StatusOr<FileHeader> DecodeFileHeader(std::string_view bytes, FileKind expected_kind,
                                                    const std::string& file);

// True if `bytes` (shorter than a header) could be the beginning of a header being written: empty,
// or a prefix of the magic followed by anything. Used to recognise a crash during file creation.
bool IsPlausibleHeaderPrefix(std::string_view bytes);

// Appends the frame of `payload` to `out`. A payload outside 1..kMaxPayloadBytes is refused with
// InvalidArgument and leaves `out` unchanged, in every build type: a frame declaring more would
// make every reader take the file for corrupt.
[[nodiscard]] Status AppendFrame(std::string_view payload, std::string& out);

// What is found at one offset of a record stream.
enum class FrameStatus {
  kOk,                // A complete frame with valid checksums.
  kTruncatedHeader,   // Fewer than kFrameHeaderBytes bytes remain.
  kBadHeader,         // Header checksum fails or the length is out of range.
  kTruncatedPayload,  // Header is valid but the payload runs past the end.
  kBadPayload,        // Payload checksum fails.
};
const char* FrameStatusName(FrameStatus status);

struct FrameView {
  FrameStatus status = FrameStatus::kOk;
  std::string_view payload;  // Set if status == kOk.
  size_t frame_bytes = 0;    // Header + payload, set if status == kOk.
};

// Examines the frame starting at `data[0]`.
FrameView ParseFrame(std::string_view data);
// The header part of ParseFrame: true, with the payload length, if the kFrameHeaderBytes at
// `header` have a valid checksum and a length in 1..kMaxPayloadBytes.
bool ParseFrameHeader(const char* header, uint32_t* length);
// Whether `payload` matches the payload checksum of a valid frame header.
bool PayloadMatches(const char* header, std::string_view payload);

// Byte helpers for the little-endian layout.
void PutFixed32(uint32_t v, char* out);
void PutFixed64(uint64_t v, char* out);
uint32_t GetFixed32(const char* p);
uint64_t GetFixed64(const char* p);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_RECORD_FORMAT_H_
