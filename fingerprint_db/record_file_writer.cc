#include "fingerprint_db/record_file_writer.h"

#include <filesystem>

namespace tagfleet::db {

StatusOr<RecordFileWriter> RecordFileWriter::Create(const std::string& path,
                                                    const FileHeader& header, bool sync_now) {
  StatusOr<FileHandle> file = FileHandle::CreateNew(path);
  if (!file.ok()) return file.status();
  RecordFileWriter w;
  w.file_ = std::move(file).value();
  TAGFLEET_RETURN_IF_ERROR(w.file_.Append(EncodeFileHeader(header)));
  w.size_bytes_ = kFileHeaderBytes;
  if (sync_now) {
    TAGFLEET_RETURN_IF_ERROR(w.file_.Sync());
    TAGFLEET_RETURN_IF_ERROR(SyncDirectory(std::filesystem::path(path).parent_path().string()));
  }
  return w;
}

Status RecordFileWriter::AppendFrames(std::string_view frames) {
  TAGFLEET_RETURN_IF_ERROR(file_.Append(frames));
  size_bytes_ += frames.size();
  return Status::Ok();
}

Status RecordFileWriter::AppendRecord(std::string_view payload) {
  frame_scratch_.clear();
  AppendFrame(payload, frame_scratch_);
  return AppendFrames(frame_scratch_);
}

}  // namespace tagfleet::db
