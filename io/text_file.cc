#include "io/text_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

namespace tagfleet::io {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

}  // namespace

StatusOr<std::string> ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    return NotFoundError(path.string() + ": no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    return InvalidArgumentError(path.string() + ": is a directory, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return UnavailableError(path.string() + ": cannot open: " + std::strerror(errno));
  }
  // Read into a string of the file's size: one copy of the bytes in memory, not two.
  std::string content;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) {
    content.resize(static_cast<size_t>(size));
    in.read(content.data(), static_cast<std::streamsize>(content.size()));
    content.resize(static_cast<size_t>(in.gcount()));
  }
  if (in.good() && in.peek() != std::ifstream::traits_type::eof()) {
    // Not a regular file, or it grew while being read.
    std::ostringstream rest;
    rest << in.rdbuf();
    content += rest.str();
  }
  if (in.bad()) return UnavailableError(path.string() + ": read failed");
  return content;
}

Status WriteTextFileAtomically(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  auto failed = [&](const std::string& what, int err) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return UnavailableError(tmp.string() + ": " + what + ": " + std::strerror(err));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return UnavailableError(tmp.string() + ": cannot create: " + std::strerror(errno));
  for (size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return failed("write failed", err);
    }
    done += static_cast<size_t>(n);
  }
  // Durable before it replaces anything: after a crash the file holds the old or the new content.
  if (::fdatasync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return failed("fdatasync failed", err);
  }
  if (::close(fd) != 0) return failed("close failed", errno);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return UnavailableError(path.string() + ": cannot replace: " + ec.message());
  }
  // The rename itself is durable only once the directory is.
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return UnavailableError(dir.string() + ": cannot open: " + std::strerror(errno));
  const int rc = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (rc != 0) return UnavailableError(dir.string() + ": fsync failed: " + std::strerror(err));
  return Status::Ok();
}

LineCursor::LineCursor(std::string_view text) : rest_(text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (rest_.substr(0, kBom.size()) == kBom) rest_.remove_prefix(kBom.size());
}

bool LineCursor::NextContentLine() {
  while (!done_) {
    const size_t newline = rest_.find('\n');
    if (newline == std::string_view::npos) {
      line_ = rest_;
      rest_ = {};
      done_ = true;
    } else {
      line_ = rest_.substr(0, newline);
      rest_.remove_prefix(newline + 1);
    }
    ++line_number_;
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    size_t first = 0;
    while (first < line_.size() && IsBlank(line_[first])) ++first;
    if (first == line_.size()) {
      if (done_) return false;
      continue;
    }
    if (line_[first] == '#') continue;
    return true;
  }
  return false;
}

}  // namespace tagfleet::io
