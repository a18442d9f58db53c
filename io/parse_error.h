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

// `text` in double quotes for an error message: control bytes escaped, long text shortened.
std::string QuoteForMessage(std::string_view text);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_PARSE_ERROR_H_
