#include "io/parse_error.h"

#include <cstdio>

#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

constexpr size_t kMaxQuotedChars = 48;

}  // namespace

Status LineError(std::string_view file, int line, std::string_view message) {
  std::string text(file);
  text += ':';
  text += std::to_string(line);
  text += ": ";
  text += message;
  return InvalidArgumentError(std::move(text));
}

Status FieldError(std::string_view file, int line, std::string_view field,
                  std::string_view message) {
  std::string text = "field \"";
  text += field;
  text += "\": ";
  text += message;
  return LineError(file, line, text);
}

Status CheckLineLength(std::string_view file, int line, std::string_view text) {
  if (text.size() <= kMaxLineBytes) return Status::Ok();
  return LineError(file, line,
                   "line is " + std::to_string(text.size()) +
                       " bytes long, more than the limit of " + std::to_string(kMaxLineBytes) +
                       " bytes");
}

std::string EscapeForMessage(std::string_view text, size_t max_chars) {
  std::string out;
  const size_t shown = std::min(text.size(), max_chars);
  for (size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c >= 0x7f) {
      // Bytes outside printable ASCII are escaped too: a terminal may take 0x9b for a control
      // sequence introducer, and a message should not carry invalid UTF-8.
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
      out += escaped;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (shown < text.size()) out += "...";
  return out;
}

std::string QuoteForMessage(std::string_view text) {
  return '"' + EscapeForMessage(text, kMaxQuotedChars) + '"';
}

}  // namespace tagfleet::io
