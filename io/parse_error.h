#ifndef TAGFLEET_IO_PARSE_ERROR_H_
#define TAGFLEET_IO_PARSE_ERROR_H_

#include <string>
#include <string_view>

#include "common/status.h"

namespace tagfleet::io {

// "<file>:<line>: <message>", the form compilers use, so editors can jump to the spot.
Status LineError(std::string_view file, int line, std::string_view message);
// "<file>:<line>: field \"<field>\": <message>".
Status FieldError(std::string_view file, int line, std::string_view field,
                  std::string_view message);
// LineError for a line longer than kMaxLineBytes (value_ranges.h), or OK.
Status CheckLineLength(std::string_view file, int line, std::string_view text);

// `text` in double quotes for an error message: every byte outside printable ASCII escaped as
// \xNN, long text shortened. Every snippet of input that goes into a message passes through it.
std::string QuoteForMessage(std::string_view text);
// The same escaping without the quotes, shortened to `max_chars` bytes of `text`.
std::string EscapeForMessage(std::string_view text, size_t max_chars);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_PARSE_ERROR_H_
