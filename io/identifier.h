#ifndef TAGFLEET_IO_IDENTIFIER_H_
#define TAGFLEET_IO_IDENTIFIER_H_

#include <string_view>

namespace tagfleet::io {

constexpr size_t kMaxIdentifierLength = 64;

// Robot ids, antenna names and layout kinds: [A-Za-z0-9_.-]{1,64}. Safe in file names, CSV
// fields, JSON keys, DDS keys and SVG text without quoting.
bool IsValidIdentifier(std::string_view text);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_IDENTIFIER_H_
