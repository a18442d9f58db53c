#include "fingerprint_db/posix_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace tagfleet::db {
namespace {

Status ErrnoStatus(const std::string& what, const std::string& path, int err) {
  std::string msg = what + " " + path + ": " + std::strerror(err);
  // ENOSPC and EDQUOT can clear once space is freed; everything else is treated as permanent.
  if (err == ENOSPC || err == EDQUOT || err == EINTR || err == EAGAIN) {
    return UnavailableError(std::move(msg));
  }
  if (err == ENOENT) return NotFoundError(std::move(msg));
  return InternalError(std::move(msg));
}

}  // namespace

FileSystem* FileSystem::Posix() {
  static FileSystem posix;
  return &posix;
}

int FileSystem::Open(const std::string& path, int flags, unsigned mode, int* fd) {
  *fd = ::open(path.c_str(), flags, static_cast<mode_t>(mode));
  return *fd < 0 ? errno : 0;
}

int FileSystem::Write(int fd, const char* data, size_t n, size_t* written) {
  const ssize_t w = ::write(fd, data, n);
  if (w < 0) return errno;
  *written = static_cast<size_t>(w);
  return 0;
}

int FileSystem::Pread(int fd, char* data, size_t n, uint64_t offset, size_t* read) {
  const ssize_t r = ::pread(fd, data, n, static_cast<off_t>(offset));
  if (r < 0) return errno;
  *read = static_cast<size_t>(r);
  return 0;
}

int FileSystem::Fdatasync(int fd) { return ::fdatasync(fd) == 0 ? 0 : errno; }
int FileSystem::Fsync(int fd) { return ::fsync(fd) == 0 ? 0 : errno; }
int FileSystem::Ftruncate(int fd, uint64_t size) {
  return ::ftruncate(fd, static_cast<off_t>(size)) == 0 ? 0 : errno;
}
int FileSystem::Rename(const std::string& from, const std::string& to) {
  return ::rename(from.c_str(), to.c_str()) == 0 ? 0 : errno;
}
int FileSystem::Unlink(const std::string& path) { return ::unlink(path.c_str()) == 0 ? 0 : errno; }
int FileSystem::Close(int fd) { return ::close(fd) == 0 ? 0 : errno; }

FileHandle::FileHandle(FileHandle&& other) noexcept
    : fs_(other.fs_), fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

FileHandle& FileHandle::operator=(FileHandle&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) fs_->Close(fd_);
    fs_ = other.fs_;
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

FileHandle::~FileHandle() {
  if (fd_ >= 0) fs_->Close(fd_);
}

StatusOr<FileHandle> FileHandle::CreateNew(const std::string& path, FileSystem* fs) {
  // O_APPEND: after Truncate the next write lands at the new end, not at the old offset.
  int fd = -1;
  if (const int err =
          fs->Open(path, O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644, &fd)) {
    return ErrnoStatus("creating", path, err);
  }
  return FileHandle(fs, fd, path);
}

StatusOr<FileHandle> FileHandle::OpenForAppend(const std::string& path, FileSystem* fs) {
  int fd = -1;
  if (const int err = fs->Open(path, O_WRONLY | O_APPEND | O_CLOEXEC, 0, &fd)) {
    return ErrnoStatus("opening", path, err);
  }
  return FileHandle(fs, fd, path);
}

Status FileHandle::Append(std::string_view bytes) {
  if (fd_ < 0) return FailedPreconditionError("append to closed file " + path_);
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    size_t n = 0;
    if (const int err = fs_->Write(fd_, p, left, &n)) {
      if (err == EINTR) continue;
      return ErrnoStatus("writing", path_, err);
    }
    p += n;
    left -= n;
  }
  return Status::Ok();
}

Status FileHandle::Sync() {
  if (fd_ < 0) return FailedPreconditionError("sync of closed file " + path_);
  if (const int err = fs_->Fdatasync(fd_)) return ErrnoStatus("fdatasync", path_, err);
  return Status::Ok();
}

Status FileHandle::Truncate(uint64_t size) {
  if (fd_ < 0) return FailedPreconditionError("truncate of closed file " + path_);
  if (const int err = fs_->Ftruncate(fd_, size)) return ErrnoStatus("truncating", path_, err);
  return Sync();
}

Status FileHandle::Close() {
  if (fd_ < 0) return Status::Ok();
  const int fd = std::exchange(fd_, -1);
  if (const int err = fs_->Close(fd)) return ErrnoStatus("closing", path_, err);
  return Status::Ok();
}

ReadableFile::ReadableFile(ReadableFile&& other) noexcept
    : fs_(other.fs_),
      fd_(std::exchange(other.fd_, -1)),
      size_(other.size_),
      path_(std::move(other.path_)) {}

ReadableFile& ReadableFile::operator=(ReadableFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) fs_->Close(fd_);
    fs_ = other.fs_;
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    path_ = std::move(other.path_);
  }
  return *this;
}

ReadableFile::~ReadableFile() {
  if (fd_ >= 0) fs_->Close(fd_);
}

StatusOr<ReadableFile> ReadableFile::Open(const std::string& path, FileSystem* fs) {
  ReadableFile f;
  f.fs_ = fs;
  f.path_ = path;
  if (const int err = fs->Open(path, O_RDONLY | O_CLOEXEC, 0, &f.fd_)) {
    f.fd_ = -1;
    return ErrnoStatus("opening", path, err);
  }
  struct stat st {};
  if (::fstat(f.fd_, &st) != 0) return ErrnoStatus("stat", path, errno);
  f.size_ = static_cast<uint64_t>(st.st_size);
  ::posix_fadvise(f.fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
  return f;
}

Status ReadableFile::ReadAt(uint64_t offset, size_t n, std::string* out) const {
  out->resize(n);
  size_t done = 0;
  while (done < n) {
    size_t got = 0;
    if (const int err = fs_->Pread(fd_, out->data() + done, n - done, offset + done, &got)) {
      if (err == EINTR) continue;
      return ErrnoStatus("reading at offset " + std::to_string(offset + done) + " of", path_, err);
    }
    if (got == 0) {
      return DataLossError(path_ + ": file ends at offset " + std::to_string(offset + done) + ", " +
                           std::to_string(n - done) + " bytes short of a read");
    }
    done += got;
  }
  return Status::Ok();
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // Closing the descriptor releases the flock.
}

StatusOr<DirectoryLock> DirectoryLock::Acquire(const std::string& dir) {
  const std::string path = dir + "/LOCK";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return ErrnoStatus("opening", path, errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      return FailedPreconditionError(dir + " is already open by another store (" + path +
                                     " is locked)");
    }
    return ErrnoStatus("locking", path, err);
  }
  DirectoryLock lock;
  lock.fd_ = fd;
  return lock;
}

Status SyncDirectory(const std::string& dir, FileSystem* fs) {
  int fd = -1;
  if (const int err = fs->Open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC, 0, &fd)) {
    return ErrnoStatus("opening directory", dir, err);
  }
  const int err = fs->Fsync(fd);
  fs->Close(fd);
  if (err != 0) return ErrnoStatus("fsync directory", dir, err);
  return Status::Ok();
}

Status TruncateFile(const std::string& path, uint64_t size, FileSystem* fs) {
  TAGFLEET_ASSIGN_OR_RETURN(FileHandle f, FileHandle::OpenForAppend(path, fs));
  TAGFLEET_RETURN_IF_ERROR(f.Truncate(size));
  return f.Close();
}

Status RemoveFile(const std::string& path, FileSystem* fs) {
  if (const int err = fs->Unlink(path)) return ErrnoStatus("removing", path, err);
  return Status::Ok();
}

Status RenameFile(const std::string& from, const std::string& to, FileSystem* fs) {
  if (const int err = fs->Rename(from, to)) return ErrnoStatus("renaming to " + to, from, err);
  return Status::Ok();
}

Status CreateDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return InternalError("creating directory " + dir + ": " + ec.message());
  return Status::Ok();
}

StatusOr<std::vector<std::string>> ListFiles(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return ErrnoStatus("listing", dir, errno);
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    struct stat st {};
    if (::stat((dir + "/" + name).c_str(), &st) == 0 && S_ISREG(st.st_mode)) names.push_back(name);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

StatusOr<uint64_t> FileSize(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return ErrnoStatus("stat", path, errno);
  return static_cast<uint64_t>(st.st_size);
}

}  // namespace tagfleet::db
