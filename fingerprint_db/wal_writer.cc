#include "fingerprint_db/wal_writer.h"

#include "fingerprint_db/db_files.h"

namespace tagfleet::db {

StatusOr<WalWriter> WalWriter::Create(const std::string& dir, uint64_t number,
                                      uint64_t segment_bytes, FileSystem* fs) {
  TAGFLEET_ASSIGN_OR_RETURN(
      RecordFileWriter file,
      RecordFileWriter::Create(dir + "/" + WalSegmentFileName(number),
                               FileHeader{kFormatVersion, FileKind::kWalSegment, number},
                               /*sync_now=*/true, fs));
  WalWriter w;
  w.dir_ = dir;
  w.number_ = number;
  w.segment_bytes_ = segment_bytes;
  w.fs_ = fs;
  w.file_ = std::move(file);
  return w;
}

Status WalWriter::Rotate() {
  TAGFLEET_ASSIGN_OR_RETURN(WalWriter next, Create(dir_, number_ + 1, segment_bytes_, fs_));
  // The old segment was synced before; an error closing it cannot undo what fdatasync made
  // durable.
  (void)file_.Close();
  *this = std::move(next);
  return Status::Ok();
}

}  // namespace tagfleet::db
