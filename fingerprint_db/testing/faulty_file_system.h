#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_FAULTY_FILE_SYSTEM_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_FAULTY_FILE_SYSTEM_H_

// A FileSystem that fails the way a full or failing disk does, on request: for the store's
// fault-injection tests.

#include <fcntl.h>

#include <atomic>
#include <cerrno>
#include <map>
#include <mutex>
#include <string>

#include "fingerprint_db/posix_file.h"

namespace tagfleet::db::testing {

class FaultyFileSystem : public FileSystem {
 public:
  // errno every write fails with (0: none). The first failing write of an episode still writes a
  // few bytes, as a disk that fills up mid-write does.
  std::atomic<int> write_error{0};
  // This many of the next fdatasyncs fail with EIO (their data reached the file, as after a real
  // failed write-back).
  std::atomic<int> fdatasync_failures{0};
  // errno for creating files whose path contains create_error_path (0: none).
  std::atomic<int> create_error{0};
  std::string create_error_path;  // Set before create_error.
  // errno for reads of files whose path contains read_error_path (0: none).
  std::atomic<int> read_error{0};
  std::string read_error_path;  // Set before read_error.

  std::atomic<int> failed_writes{0};
  std::atomic<int> failed_syncs{0};
  std::atomic<int> failed_creates{0};
  std::atomic<int> failed_reads{0};

  int Open(const std::string& path, int flags, unsigned mode, int* fd) override {
    if ((flags & O_CREAT) && create_error != 0 &&
        path.find(create_error_path) != std::string::npos) {
      ++failed_creates;
      return create_error;
    }
    const int err = FileSystem::Open(path, flags, mode, fd);
    if (err == 0) {
      std::lock_guard<std::mutex> lock(mu_);
      paths_[*fd] = path;
    }
    return err;
  }

  int Write(int fd, const char* data, size_t n, size_t* written) override {
    if (const int err = write_error.load()) {
      if (!partial_written_ && n > 4) {
        partial_written_ = true;
        return FileSystem::Write(fd, data, 4, written);
      }
      ++failed_writes;
      return err;
    }
    partial_written_ = false;
    return FileSystem::Write(fd, data, n, written);
  }

  int Fdatasync(int fd) override {
    int left = fdatasync_failures.load();
    while (left > 0) {
      if (fdatasync_failures.compare_exchange_weak(left, left - 1)) {
        ++failed_syncs;
        return EIO;
      }
    }
    return FileSystem::Fdatasync(fd);
  }

  int Pread(int fd, char* data, size_t n, uint64_t offset, size_t* read) override {
    if (read_error != 0) {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = paths_.find(fd);
      if (it != paths_.end() && it->second.find(read_error_path) != std::string::npos) {
        ++failed_reads;
        return read_error;
      }
    }
    return FileSystem::Pread(fd, data, n, offset, read);
  }

  int Close(int fd) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      paths_.erase(fd);
    }
    return FileSystem::Close(fd);
  }

 private:
  std::mutex mu_;
  std::map<int, std::string> paths_;
  std::atomic<bool> partial_written_{false};
};

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_FAULTY_FILE_SYSTEM_H_
