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
// file and the errno text. Reads use pread(2), not a memory map, so that a read error is an error
// (EIO) and not a SIGBUS.
namespace tagfleet::db {

// The system calls the store makes on files, behind one seam so that tests can make them fail the
// way a full or failing disk does (ENOSPC, EIO, a failed fdatasync). Each returns 0 or an errno
// value; the defaults call the kernel.
class FileSystem {
 public:
  virtual ~FileSystem() = default;
  // The kernel's; what every store uses unless StoreOptions::file_system says otherwise.
  static FileSystem* Posix();

  virtual int Open(const std::string& path, int flags, unsigned mode, int* fd);
  virtual int Write(int fd, const char* data, size_t n, size_t* written);
  virtual int Pread(int fd, char* data, size_t n, uint64_t offset, size_t* read);
  virtual int Fdatasync(int fd);
  virtual int Fsync(int fd);  // Of a directory.
  virtual int Ftruncate(int fd, uint64_t size);
  virtual int Rename(const std::string& from, const std::string& to);
  virtual int Unlink(const std::string& path);
  virtual int Close(int fd);
};

// An owned file descriptor. Move-only; the destructor closes without reporting errors, so callers
// that care about durability call Sync() and Close() explicitly.
class FileHandle {
 public:
  FileHandle() = default;
  FileHandle(FileSystem* fs, int fd, std::string path) : fs_(fs), fd_(fd), path_(std::move(path)) {}
  FileHandle(FileHandle&& other) noexcept;
  FileHandle& operator=(FileHandle&& other) noexcept;
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;
  ~FileHandle();

  // Creates a new file (fails if it exists) for appending.
  [[nodiscard]] static StatusOr<FileHandle> CreateNew(const std::string& path,
                                                      FileSystem* fs = FileSystem::Posix());
  // Opens an existing file for writing at its end.
  [[nodiscard]] static StatusOr<FileHandle> OpenForAppend(const std::string& path,
                                                          FileSystem* fs = FileSystem::Posix());

  [[nodiscard]] Status Append(std::string_view bytes);
  // fdatasync(2): the data and the size are on stable storage when this returns OK.
  [[nodiscard]] Status Sync();
  // ftruncate(2) to `size`, then fdatasync(2); appends continue at the new end.
  [[nodiscard]] Status Truncate(uint64_t size);
  [[nodiscard]] Status Close();

  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  FileSystem* fs_ = FileSystem::Posix();
  int fd_ = -1;
  std::string path_;
};

// A file opened for reading with pread(2).
class ReadableFile {
 public:
  ReadableFile() = default;
  ReadableFile(ReadableFile&& other) noexcept;
  ReadableFile& operator=(ReadableFile&& other) noexcept;
  ReadableFile(const ReadableFile&) = delete;
  ReadableFile& operator=(const ReadableFile&) = delete;
  ~ReadableFile();

  [[nodiscard]] static StatusOr<ReadableFile> Open(const std::string& path,
                                                   FileSystem* fs = FileSystem::Posix());
  // Exactly `n` bytes at `offset` into *out; an error (naming the file and offset) if the file
  // is shorter or the read fails.
  [[nodiscard]] Status ReadAt(uint64_t offset, size_t n, std::string* out) const;
  // The size when the file was opened.
  uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  FileSystem* fs_ = FileSystem::Posix();
  int fd_ = -1;
  uint64_t size_ = 0;
  std::string path_;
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
[[nodiscard]] Status SyncDirectory(const std::string& dir, FileSystem* fs = FileSystem::Posix());
// Truncates `path` to `size` bytes and syncs it.
[[nodiscard]] Status TruncateFile(const std::string& path, uint64_t size,
                                  FileSystem* fs = FileSystem::Posix());
[[nodiscard]] Status RemoveFile(const std::string& path, FileSystem* fs = FileSystem::Posix());
[[nodiscard]] Status RenameFile(const std::string& from, const std::string& to,
                                FileSystem* fs = FileSystem::Posix());
[[nodiscard]] Status CreateDirectories(const std::string& dir);
// Names (not paths) of the regular files in `dir`, sorted.
[[nodiscard]] StatusOr<std::vector<std::string>> ListFiles(const std::string& dir);
// Size of a file in bytes.
[[nodiscard]] StatusOr<uint64_t> FileSize(const std::string& path);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_POSIX_FILE_H_
