#ifndef TAGFLEET_IO_NUMBER_FORMAT_H_
#define TAGFLEET_IO_NUMBER_FORMAT_H_

#include <optional>
#include <string>
#include <string_view>

namespace tagfleet::io {

// Shortest decimal text that reads back as exactly `value` (std::to_chars), e.g. "12.5", "1e-07".
std::string FormatDouble(double value);
void AppendDouble(std::string& out, double value);

// Why a field is not a usable real number.
enum class NumberError { kNone, kEmpty, kNotANumber, kNotFinite, kOutOfRange };

struct ParsedDouble {
  double value = 0.0;
  NumberError error = NumberError::kNone;
};

// Parses the whole of `text` as a finite decimal number (an optional leading '+' is accepted).
// "nan" and "inf" are kNotFinite, magnitudes beyond double range (1e400, 1e-400) kOutOfRange;
// anything else that is not entirely a number is kNotANumber.
ParsedDouble ParseFiniteDouble(std::string_view text);

// A human-readable reason for a NumberError, e.g. "\"abc\" is not a number".
std::string DescribeNumberError(NumberError error, std::string_view text);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_NUMBER_FORMAT_H_
