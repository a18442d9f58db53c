#ifndef TAGFLEET_FINGERPRINT_DB_RECORD_FILE_READER_H_
#define TAGFLEET_FINGERPRINT_DB_RECORD_FILE_READER_H_

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "common/status.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_format.h"

namespace tagfleet::db {

// Called with each intact record payload and the offset of its frame. A non-OK return stops the
// scan; the scan then fails with that status prefixed by the file name and offset.
using RecordVisitor = std::function<Status(std::string_view payload, uint64_t offset)>;

struct RecordFileScan {
  FileHeader header;
  uint64_t file_bytes = 0;
  uint64_t records = 0;
  // Offset just past the last intact record. Equals file_bytes unless a torn tail was found.
  uint64_t valid_end = 0;
  // Set when bytes after valid_end hold no intact record and the file may end torn.
  bool torn_tail = false;
  std::string torn_reason;  // E.g. "truncated record payload at offset 4711".
  // With torn_tail: the damaged last frame was written completely (its header is intact and the
  // payload is all there but fails its checksum, or the bytes are not the zeros a file system
  // leaves for an unwritten extension). A write cut short by a crash cannot leave that; damage
  // after the write can, to a record that may have been synced and acknowledged.
  bool tail_written = false;
};

// Reads a file of framed records (record_format.h) with pread, in bounded pieces (one frame at a
// time), and classifies damage:
//   - a damaged frame followed somewhere later by an intact frame is corruption: DataLoss naming
//     the file and the damaged frame's offset;
//   - a damaged frame with no intact frame after it is a torn tail if `may_have_torn_tail` (the
//     newest WAL segment, the only file a crash can leave half-written): the scan succeeds with
//     torn_tail set and valid_end at the damaged frame; otherwise DataLoss.
// The header must be complete: callers handle files shorter than a header before scanning.
[[nodiscard]] StatusOr<RecordFileScan> ScanRecordFile(const std::string& path, FileKind kind,
                                                      bool may_have_torn_tail,
                                                      const RecordVisitor& visit,
                                                      FileSystem* fs = FileSystem::Posix());

// Same, over bytes already in memory; `path` is used only in messages.
[[nodiscard]] StatusOr<RecordFileScan> ScanRecordBytes(std::string_view bytes,
                                                       const std::string& path, FileKind kind,
                                                       bool may_have_torn_tail,
                                                       const RecordVisitor& visit);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_RECORD_FILE_READER_H_
