#ifndef TAGFLEET_FINGERPRINT_DB_WAL_WRITER_H_
#define TAGFLEET_FINGERPRINT_DB_WAL_WRITER_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"
#include "fingerprint_db/record_file_writer.h"

namespace tagfleet::db {

// The write end of the log: the current segment file and rotation to the next one. Not
// thread-safe; FingerprintStore calls it under its sync lock.
class WalWriter {
 public:
  WalWriter() = default;

  // Creates segment `number` in `dir` with a synced header and directory entry.
  [[nodiscard]] static StatusOr<WalWriter> Create(const std::string& dir, uint64_t number,
                                                  uint64_t segment_bytes,
                                                  FileSystem* fs = FileSystem::Posix());

  // Appends whole frames to the current segment (to the page cache; Sync makes them durable).
  [[nodiscard]] Status Write(std::string_view frames) { return file_.AppendFrames(frames); }
  [[nodiscard]] Status Sync() { return file_.Sync(); }
  // Cuts the current segment back to what its last successful Sync made durable.
  [[nodiscard]] Status Rewind() { return file_.Rewind(); }
  // Starts the next segment and then closes the current one, which the caller has synced. If the
  // next cannot be created (a full disk) the current one stays open and in use.
  [[nodiscard]] Status Rotate();

  // The current segment has reached the rotation size.
  bool full() const { return file_.size_bytes() >= segment_bytes_; }
  uint64_t segment_number() const { return number_; }
  uint64_t segment_size_bytes() const { return file_.size_bytes(); }
  bool is_open() const { return file_.is_open(); }
  [[nodiscard]] Status Close() { return file_.Close(); }

 private:
  std::string dir_;
  uint64_t number_ = 0;
  uint64_t segment_bytes_ = 0;
  FileSystem* fs_ = FileSystem::Posix();
  RecordFileWriter file_;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_WAL_WRITER_H_
