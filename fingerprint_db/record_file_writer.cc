#include "fingerprint_db/record_file_writer.h"

#include <filesystem>

namespace tagfleet::db {

StatusOr<RecordFileWriter> RecordFileWriter::Create(const std::string& path,
                                                    const FileHeader& header, bool sync_now,
                                                    FileSystem* fs) {
  TAGFLEET_ASSIGN_OR_RETURN(FileHandle file, FileHandle::CreateNew(path, fs));
  RecordFileWriter w;
  w.file_ = std::move(file);
  Status s = w.file_.Append(EncodeFileHeader(header));
  if (s.ok() && sync_now) {
    s = w.file_.Sync();
    if (s.ok()) s = SyncDirectory(std::filesystem::path(path).parent_path().string(), fs);
  }
  if (!s.ok()) {
    (void)w.file_.Close();
    (void)RemoveFile(path, fs);  // If this fails too, recovery removes a short newest segment.
    return s;
  }
  w.size_bytes_ = kFileHeaderBytes;
  if (sync_now) w.synced_bytes_ = kFileHeaderBytes;
  return w;
}

Status RecordFileWriter::Sync() {
  TAGFLEET_RETURN_IF_ERROR(file_.Sync());
  synced_bytes_ = size_bytes_;
  return Status::Ok();
}

Status RecordFileWriter::Rewind() {
  TAGFLEET_RETURN_IF_ERROR(file_.Truncate(synced_bytes_));
  size_bytes_ = synced_bytes_;
  return Status::Ok();
}

Status RecordFileWriter::AppendFrames(std::string_view frames) {
  TAGFLEET_RETURN_IF_ERROR(file_.Append(frames));
  size_bytes_ += frames.size();
  return Status::Ok();
}

Status RecordFileWriter::AppendRecord(std::string_view payload) {
  frame_scratch_.clear();
  TAGFLEET_RETURN_IF_ERROR(AppendFrame(payload, frame_scratch_));
  return AppendFrames(frame_scratch_);
}

}  // namespace tagfleet::db
