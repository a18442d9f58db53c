#include "fingerprint_db/wal_writer.h"

#include "fingerprint_db/db_files.h"

namespace tagfleet::db {

StatusOr<WalWriter> WalWriter::Create(const std::string& dir, uint64_t number,
                                      uint64_t segment_bytes, FileSystem* fs) {
  StatusOr<RecordFileWriter> file =
      RecordFileWriter::Create(dir + "/" + WalSegmentFileName(number),
                               FileHeader{kFormatVersion, FileKind::kWalSegment, number},
                               /*sync_now=*/true, fs);
  if (!file.ok()) return file.status();
  WalWriter w;
  w.dir_ = dir;
  w.number_ = number;
  w.segment_bytes_ = segment_bytes;
  w.fs_ = fs;
  w.file_ = std::move(file).value();
  return w;
}

Status WalWriter::Rotate() {
  StatusOr<WalWriter> next = Create(dir_, number_ + 1, segment_bytes_, fs_);
  if (!next.ok()) return next.status();
  // The old segment was synced before; an error closing it cannot undo what fdatasync made
  // durable.
  (void)file_.Close();
  *this = std::move(next).value();
  return Status::Ok();
}

}  // namespace tagfleet::db
