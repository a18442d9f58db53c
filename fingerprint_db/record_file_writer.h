#ifndef TAGFLEET_FINGERPRINT_DB_RECORD_FILE_WRITER_H_
#define TAGFLEET_FINGERPRINT_DB_RECORD_FILE_WRITER_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_format.h"

namespace tagfleet::db {

// Appends framed records to a new file that starts with a file header. Not thread-safe.
class RecordFileWriter {
 public:
  RecordFileWriter() = default;

  // Creates `path` (which must not exist), writes the header and, if `sync_now`, makes file and
  // directory entry durable before returning, so a crash never leaves a segment that is listed
  // but headerless (the header-removal rule in recovery covers only the crash inside this call).
  // A file whose header cannot be written is removed again, so a full disk leaves no headerless
  // file behind.
  [[nodiscard]] static StatusOr<RecordFileWriter> Create(const std::string& path,
                                                         const FileHeader& header, bool sync_now,
                                                         FileSystem* fs = FileSystem::Posix());

  // Appends already framed bytes (one or more whole frames).
  [[nodiscard]] Status AppendFrames(std::string_view frames);
  // Frames and appends one payload.
  [[nodiscard]] Status AppendRecord(std::string_view payload);
  // fdatasync; on success everything appended so far is the synced length.
  [[nodiscard]] Status Sync();
  // Cuts the file back to its synced length (ftruncate, fdatasync): what was appended since the
  // last successful Sync is gone, whether its write or its sync failed. After a failed fdatasync
  // the kernel may have dropped the dirty pages, so the data must be written again, not synced
  // again.
  [[nodiscard]] Status Rewind();
  [[nodiscard]] Status Close() { return file_.Close(); }

  uint64_t size_bytes() const { return size_bytes_; }
  uint64_t synced_bytes() const { return synced_bytes_; }
  const std::string& path() const { return file_.path(); }
  bool is_open() const { return file_.is_open(); }

 private:
  FileHandle file_;
  uint64_t size_bytes_ = 0;
  uint64_t synced_bytes_ = 0;
  std::string frame_scratch_;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_RECORD_FILE_WRITER_H_
