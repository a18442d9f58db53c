#ifndef TAGFLEET_FINGERPRINT_DB_POSIX_FILE_H_
#define TAGFLEET_FINGERPRINT_DB_POSIX_FILE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

// Thin RAII wrappers over the POSIX calls the log needs: every failure becomes a Status naming the
// file and the errno text.
namespace tagfleet::db {

// An owned file descriptor. Move-only; the destructor closes without reporting errors, so callers
// that care about durability call Sync() and Close() explicitly.
class FileHandle {
 public:
  FileHandle() = default;
  explicit FileHandle(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  FileHandle(FileHandle&& other) noexcept;
  FileHandle& operator=(FileHandle&& other) noexcept;
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;
  ~FileHandle();

  // Creates a new file (fails if it exists) for appending.
  [[nodiscard]] static StatusOr<FileHandle> CreateNew(const std::string& path);
  // Opens an existing file for writing at its end.
  [[nodiscard]] static StatusOr<FileHandle> OpenForAppend(const std::string& path);

  [[nodiscard]] Status Append(std::string_view bytes);
  // fdatasync(2): the data and the size are on stable storage when this returns OK.
  [[nodiscard]] Status Sync();
  [[nodiscard]] Status Close();

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

// A read-only memory map of a whole file (an empty file maps to an empty view).
class MappedFile {
 public:
  MappedFile() = default;
  MappedFile(MappedFile&& other) noexcept;
  MappedFile& operator=(MappedFile&& other) noexcept;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  [[nodiscard]] static StatusOr<MappedFile> Open(const std::string& path);
  std::string_view data() const { return {static_cast<const char*>(addr_), size_}; }

 private:
  void* addr_ = nullptr;
  size_t size_ = 0;
};

// An exclusive advisory lock (flock) on dir/LOCK, held while the object lives. The kernel drops it
// when the process dies, so a killed writer never blocks the next open.
class DirectoryLock {
 public:
  DirectoryLock() = default;
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();

  // Fails with FailedPrecondition if another process (or another open store) holds the lock.
  [[nodiscard]] static StatusOr<DirectoryLock> Acquire(const std::string& dir);

 private:
  int fd_ = -1;
};

// fsync(2) on a directory, so that created, renamed and removed entries are durable.
[[nodiscard]] Status SyncDirectory(const std::string& dir);
// Truncates `path` to `size` bytes and syncs it.
[[nodiscard]] Status TruncateFile(const std::string& path, uint64_t size);
[[nodiscard]] Status RemoveFile(const std::string& path);
[[nodiscard]] Status RenameFile(const std::string& from, const std::string& to);
[[nodiscard]] Status CreateDirectories(const std::string& dir);
// Names (not paths) of the regular files in `dir`, sorted.
[[nodiscard]] StatusOr<std::vector<std::string>> ListFiles(const std::string& dir);
// Size of a file in bytes.
[[nodiscard]] StatusOr<uint64_t> FileSize(const std::string& path);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_POSIX_FILE_H_
