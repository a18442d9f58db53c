#include "io/text_file.h"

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
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return UnavailableError(tmp.string() + ": cannot create: " + std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) return UnavailableError(tmp.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return UnavailableError(path.string() + ": cannot replace: " + ec.message());
  }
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
