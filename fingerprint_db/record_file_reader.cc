#include "fingerprint_db/record_file_reader.h"

#include <algorithm>
#include <optional>

#include "fingerprint_db/posix_file.h"

namespace tagfleet::db {
namespace {

// Where the scanned bytes come from: memory, or a file read piece by piece.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Bytes [offset, offset + n), n <= size() - offset; the view lasts until the next Read.
  virtual StatusOr<std::string_view> Read(uint64_t offset, size_t n) = 0;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  uint64_t size() const override { return bytes_.size(); }
  StatusOr<std::string_view> Read(uint64_t offset, size_t n) override {
    return bytes_.substr(offset, n);
  }

 private:
  std::string_view bytes_;
};

class FileSource : public ByteSource {
 public:
  explicit FileSource(ReadableFile file) : file_(std::move(file)) {}
  uint64_t size() const override { return file_.size(); }
  StatusOr<std::string_view> Read(uint64_t offset, size_t n) override {
    TAGFLEET_RETURN_IF_ERROR(file_.ReadAt(offset, n, &buffer_));
    return std::string_view(buffer_);
  }

 private:
  ReadableFile file_;
  std::string buffer_;
};

struct Frame {
  FrameStatus status = FrameStatus::kOk;
  std::string_view payload;  // kOk only; valid until the source's next Read.
  uint64_t frame_bytes = 0;
};

StatusOr<Frame> ReadFrame(ByteSource& source, uint64_t offset) {
  Frame f;
  const uint64_t left = source.size() - offset;
  if (left < kFrameHeaderBytes) {
    f.status = FrameStatus::kTruncatedHeader;
    return f;
  }
  TAGFLEET_ASSIGN_OR_RETURN(std::string_view head, source.Read(offset, kFrameHeaderBytes));
  char header[kFrameHeaderBytes];
  std::copy(head.begin(), head.end(), header);
  uint32_t length = 0;
  if (!ParseFrameHeader(header, &length)) {
    f.status = FrameStatus::kBadHeader;
    return f;
  }
  if (left - kFrameHeaderBytes < length) {
    f.status = FrameStatus::kTruncatedPayload;
    return f;
  }
  TAGFLEET_ASSIGN_OR_RETURN(std::string_view payload,
                            source.Read(offset + kFrameHeaderBytes, length));
  if (!PayloadMatches(header, payload)) {
    f.status = FrameStatus::kBadPayload;
    return f;
  }
  f.payload = payload;
  f.frame_bytes = kFrameHeaderBytes + length;
  return f;
}

// Offset of the first intact frame at or after `from`, or nullopt. An intact frame needs both
// checksums to match, so a false positive has probability about 2^-64 per position. Reads the
// rest of the file in windows, checking each position's header checksum first.
StatusOr<std::optional<uint64_t>> FindIntactFrame(ByteSource& source, uint64_t from) {
  constexpr uint64_t kWindow = uint64_t{1} << 20;
  std::string window;
  for (uint64_t start = from; start + kFrameHeaderBytes <= source.size();) {
    const uint64_t n = std::min<uint64_t>(kWindow + kFrameHeaderBytes - 1, source.size() - start);
    TAGFLEET_ASSIGN_OR_RETURN(std::string_view bytes, source.Read(start, n));
    window.assign(bytes.data(), bytes.size());
    for (uint64_t i = 0; i + kFrameHeaderBytes <= window.size(); ++i) {
      uint32_t length = 0;
      if (!ParseFrameHeader(window.data() + i, &length)) continue;
      TAGFLEET_ASSIGN_OR_RETURN(Frame frame, ReadFrame(source, start + i));
      if (frame.status == FrameStatus::kOk) return std::optional<uint64_t>(start + i);
    }
    start += window.size() - (kFrameHeaderBytes - 1);
  }
  return std::optional<uint64_t>();
}

// Whether bytes [from, end) of the source are all zero.
StatusOr<bool> AllZero(ByteSource& source, uint64_t from) {
  constexpr uint64_t kPiece = uint64_t{1} << 20;
  for (uint64_t o = from; o < source.size(); o += kPiece) {
    TAGFLEET_ASSIGN_OR_RETURN(std::string_view bytes,
                              source.Read(o, std::min(kPiece, source.size() - o)));
    if (std::any_of(bytes.begin(), bytes.end(), [](char c) { return c != 0; })) return false;
  }
  return true;
}

StatusOr<RecordFileScan> Scan(ByteSource& source, const std::string& path, FileKind kind,
                              bool may_have_torn_tail, const RecordVisitor& visit) {
  RecordFileScan scan;
  scan.file_bytes = source.size();
  TAGFLEET_ASSIGN_OR_RETURN(std::string_view head,
                            source.Read(0, std::min<uint64_t>(kFileHeaderBytes, source.size())));
  TAGFLEET_ASSIGN_OR_RETURN(scan.header, DecodeFileHeader(head, kind, path));

  uint64_t offset = kFileHeaderBytes;
  while (offset < source.size()) {
    TAGFLEET_ASSIGN_OR_RETURN(Frame frame, ReadFrame(source, offset));
    if (frame.status != FrameStatus::kOk) {
      const std::string what =
          std::string(FrameStatusName(frame.status)) + " at offset " + std::to_string(offset);
      TAGFLEET_ASSIGN_OR_RETURN(std::optional<uint64_t> next, FindIntactFrame(source, offset + 1));
      if (next.has_value()) {
        return DataLossError(path + ": corrupt record: " + what +
                             ", followed by an intact record at offset " + std::to_string(*next));
      }
      if (!may_have_torn_tail) {
        return DataLossError(path + ": corrupt record: " + what + " (" +
                             std::string(FileKindName(kind)) +
                             " that must be complete: only the newest segment may end torn)");
      }
      scan.torn_tail = true;
      scan.torn_reason = what;
      scan.valid_end = offset;
      if (frame.status == FrameStatus::kBadPayload) {
        scan.tail_written = true;
      } else if (frame.status == FrameStatus::kBadHeader) {
        TAGFLEET_ASSIGN_OR_RETURN(bool zeros, AllZero(source, offset));
        scan.tail_written = !zeros;
      }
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

}  // namespace

StatusOr<RecordFileScan> ScanRecordBytes(std::string_view bytes, const std::string& path,
                                         FileKind kind, bool may_have_torn_tail,
                                         const RecordVisitor& visit) {
  MemorySource source(bytes);
  return Scan(source, path, kind, may_have_torn_tail, visit);
}

StatusOr<RecordFileScan> ScanRecordFile(const std::string& path, FileKind kind,
                                        bool may_have_torn_tail, const RecordVisitor& visit,
                                        FileSystem* fs) {
  TAGFLEET_ASSIGN_OR_RETURN(ReadableFile file, ReadableFile::Open(path, fs));
  FileSource source(std::move(file));
  return Scan(source, path, kind, may_have_torn_tail, visit);
}

}  // namespace tagfleet::db
