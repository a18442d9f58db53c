#include "io/parse_error.h"

#include <cstdio>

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

std::string QuoteForMessage(std::string_view text) {
  std::string out = "\"";
  const size_t shown = std::min(text.size(), kMaxQuotedChars);
  for (size_t i = 0; i < shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20 || c == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", c);
      out += escaped;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (shown < text.size()) out += "...";
  out += '"';
  return out;
}

}  // namespace tagfleet::io
