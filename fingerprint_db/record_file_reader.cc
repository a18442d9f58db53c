#include "fingerprint_db/record_file_reader.h"

#include "fingerprint_db/posix_file.h"

namespace tagfleet::db {
namespace {

// Offset of the first intact frame at or after `from`, or npos. An intact frame needs both
// checksums to match, so a false positive has probability about 2^-64 per position.
size_t FindIntactFrame(std::string_view bytes, size_t from) {
  for (size_t o = from; o + kFrameHeaderBytes <= bytes.size(); ++o) {
    if (ParseFrame(bytes.substr(o)).status == FrameStatus::kOk) return o;
  }
  return std::string_view::npos;
}

}  // namespace

StatusOr<RecordFileScan> ScanRecordBytes(std::string_view bytes, const std::string& path,
                                         FileKind kind, bool may_have_torn_tail,
                                         const RecordVisitor& visit) {
  RecordFileScan scan;
  scan.file_bytes = bytes.size();
  StatusOr<FileHeader> header = DecodeFileHeader(bytes, kind, path);
  if (!header.ok()) return header.status();
  scan.header = *header;

  size_t offset = kFileHeaderBytes;
  while (offset < bytes.size()) {
    const FrameView frame = ParseFrame(bytes.substr(offset));
    if (frame.status != FrameStatus::kOk) {
      const std::string what =
          std::string(FrameStatusName(frame.status)) + " at offset " + std::to_string(offset);
      const size_t next = FindIntactFrame(bytes, offset + 1);
      if (next != std::string_view::npos) {
        return DataLossError(path + ": corrupt record: " + what +
                             ", followed by an intact record at offset " + std::to_string(next));
      }
      if (!may_have_torn_tail) {
        return DataLossError(path + ": corrupt record: " + what + " (" +
                             std::string(FileKindName(kind)) +
                             " that must be complete: only the newest segment may end torn)");
      }
      scan.torn_tail = true;
      scan.torn_reason = what;
      scan.valid_end = offset;
      return scan;
    }
    if (visit) {
      const Status s = visit(frame.payload, offset);
      if (!s.ok()) {
        return Status(s.code(),
                      path + ": record at offset " + std::to_string(offset) + ": " + s.message());
      }
    }
    ++scan.records;
    offset += frame.frame_bytes;
  }
  scan.valid_end = offset;
  return scan;
}

StatusOr<RecordFileScan> ScanRecordFile(const std::string& path, FileKind kind,
                                        bool may_have_torn_tail, const RecordVisitor& visit) {
  StatusOr<MappedFile> file = MappedFile::Open(path);
  if (!file.ok()) return file.status();
  return ScanRecordBytes(file->data(), path, kind, may_have_torn_tail, visit);
}

}  // namespace tagfleet::db
