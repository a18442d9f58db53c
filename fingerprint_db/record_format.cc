#include "fingerprint_db/record_format.h"

#include <cstring>

#include "common/crc32c.h"

namespace tagfleet::db {

const char* FileKindName(FileKind kind) {
  switch (kind) {
    case FileKind::kWalSegment:
      return "write-ahead log segment";
    case FileKind::kSnapshot:
      return "snapshot";
  }
  return "unknown";
}

const char* FrameStatusName(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kTruncatedHeader:
      return "truncated record header";
    case FrameStatus::kBadHeader:
      return "bad record header checksum or length";
    case FrameStatus::kTruncatedPayload:
      return "truncated record payload";
    case FrameStatus::kBadPayload:
      return "bad record payload checksum";
  }
  return "unknown";
}

void PutFixed32(uint32_t v, char* out) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

void PutFixed64(uint64_t v, char* out) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

uint32_t GetFixed32(const char* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(p[i])) << (8 * i);
  return v;
}

uint64_t GetFixed64(const char* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(p[i])) << (8 * i);
  return v;
}

std::string EncodeFileHeader(const FileHeader& header) {
  std::string out(kFileHeaderBytes, '\0');
  std::memcpy(out.data(), kMagic, sizeof(kMagic));
  PutFixed32(header.format_version, out.data() + 8);
  PutFixed32(static_cast<uint32_t>(header.kind), out.data() + 12);
  PutFixed64(header.file_number, out.data() + 16);
  PutFixed32(Crc32c(out.data(), 28), out.data() + 28);
  return out;
}

StatusOr<FileHeader> DecodeFileHeader(std::string_view bytes, FileKind expected_kind,
                                      const std::string& file) {
  if (bytes.size() < kFileHeaderBytes) {
    return DataLossError(file + ": truncated header: " + std::to_string(bytes.size()) +
                         " bytes, a header has " + std::to_string(kFileHeaderBytes));
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return DataLossError(file +
                         ": not a tagfleet fingerprint-database file (bad magic at offset 0)");
  }
  FileHeader h;
  h.format_version = GetFixed32(bytes.data() + 8);
  if (h.format_version > kFormatVersion) {
    return FailedPreconditionError(
        file + ": written by a newer tagfleet (format " + std::to_string(h.format_version) + " > " +
        std::to_string(kFormatVersion) + "); upgrade tagfleet to open this database");
  }
  if (GetFixed32(bytes.data() + 28) != Crc32c(bytes.data(), 28)) {
    return DataLossError(file + ": file header checksum mismatch at offset 0");
  }
  if (h.format_version < kOldestReadableFormatVersion) {
    return DataLossError(file + ": invalid format version " + std::to_string(h.format_version) +
                         " at offset 8");
  }
  const uint32_t kind = GetFixed32(bytes.data() + 12);
  if (kind != static_cast<uint32_t>(FileKind::kWalSegment) &&
      kind != static_cast<uint32_t>(FileKind::kSnapshot)) {
    return DataLossError(file + ": unknown file kind " + std::to_string(kind) + " at offset 12");
  }
  h.kind = static_cast<FileKind>(kind);
  if (h.kind != expected_kind) {
    return DataLossError(file + ": is a " + FileKindName(h.kind) + ", expected a " +
                         FileKindName(expected_kind));
  }
  h.file_number = GetFixed64(bytes.data() + 16);
  return h;
}

bool IsPlausibleHeaderPrefix(std::string_view bytes) {
  if (bytes.size() >= kFileHeaderBytes) return false;
  const size_t n = std::min(bytes.size(), sizeof(kMagic));
  // An empty file maps to a null data(), and memcmp's pointers must not be null even for n = 0.
  return n == 0 || std::memcmp(bytes.data(), kMagic, n) == 0;
}

Status AppendFrame(std::string_view payload, std::string& out) {
  if (payload.empty() || payload.size() > kMaxPayloadBytes) {
    return InvalidArgumentError("record of " + std::to_string(payload.size()) +
                                " bytes: a record holds 1 to " + std::to_string(kMaxPayloadBytes) +
                                " bytes");
  }
  char header[kFrameHeaderBytes];
  PutFixed32(static_cast<uint32_t>(payload.size()), header);
  PutFixed32(Crc32c(payload), header + 4);
  PutFixed32(Crc32c(header, 8), header + 8);
  out.append(header, kFrameHeaderBytes);
  out.append(payload);
  return Status::Ok();
}

bool ParseFrameHeader(const char* header, uint32_t* length) {
  *length = GetFixed32(header);
  return GetFixed32(header + 8) == Crc32c(header, 8) && *length > 0 && *length <= kMaxPayloadBytes;
}

bool PayloadMatches(const char* header, std::string_view payload) {
  return GetFixed32(header + 4) == Crc32c(payload);
}

FrameView ParseFrame(std::string_view data) {
  FrameView v;
  if (data.size() < kFrameHeaderBytes) {
    v.status = FrameStatus::kTruncatedHeader;
    return v;
  }
  uint32_t length = 0;
  if (!ParseFrameHeader(data.data(), &length)) {
    v.status = FrameStatus::kBadHeader;
    return v;
  }
  if (data.size() - kFrameHeaderBytes < length) {
    v.status = FrameStatus::kTruncatedPayload;
    return v;
  }
  const std::string_view payload = data.substr(kFrameHeaderBytes, length);
  if (!PayloadMatches(data.data(), payload)) {
    v.status = FrameStatus::kBadPayload;
    return v;
  }
  v.payload = payload;
  v.frame_bytes = kFrameHeaderBytes + length;
  return v;
}

}  // namespace tagfleet::db
