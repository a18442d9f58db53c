#ifndef TAGFLEET_IO_TEXT_FILE_H_
#define TAGFLEET_IO_TEXT_FILE_H_

#include <filesystem>
#include <string>
#include <string_view>

#include "common/status.h"

namespace tagfleet::io {

// The whole file as bytes, held once in memory. A missing file is kNotFound; other failures
// kUnavailable.
[[nodiscard]] StatusOr<std::string> ReadTextFile(const std::filesystem::path& path);

// Writes `content` to a temporary sibling, fdatasyncs it, renames it over `path` and fsyncs the
// directory, so that readers never see a half-written file and a crash leaves the old or the new
// content (mapper.json, the calibration copy, every CSV and graph output).
[[nodiscard]] Status WriteTextFileAtomically(const std::filesystem::path& path,
                                             std::string_view content);

// Splits text into physical lines (1-based numbers) for the line-oriented readers: strips a
// UTF-8 byte-order mark, a trailing '\r' (CRLF files) and reports whether a line is blank or a
// '#' comment.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text);
  // Moves to the next line that is neither blank nor a comment; false at the end.
  bool NextContentLine();
  std::string_view line() const { return line_; }
  int line_number() const { return line_number_; }

 private:
  std::string_view rest_;
  std::string_view line_;
  int line_number_ = 0;
  bool done_ = false;
};

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TEXT_FILE_H_
