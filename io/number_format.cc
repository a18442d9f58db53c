#include "io/number_format.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "io/parse_error.h"

namespace tagfleet::io {

std::string FormatDouble(double value) {
  std::string out;
  AppendDouble(out, value);
  return out;
}

void AppendDouble(std::string& out, double value) {
  // 32 characters hold the longest shortest-round-trip double ("-2.2250738585072014e-308").
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

ParsedDouble ParseFiniteDouble(std::string_view text) {
  if (text.empty()) return {0.0, NumberError::kEmpty};
  std::string_view digits = text;
  // from_chars rejects a leading '+', which spreadsheets and some loggers write.
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '-' || digits.front() == '+') {
      return {0.0, NumberError::kNotANumber};
    }
  }
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto result = std::from_chars(digits.data(), end, value, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
    return {0.0, NumberError::kOutOfRange};
  }
  if (result.ec != std::errc() || result.ptr != end) return {0.0, NumberError::kNotANumber};
  if (!std::isfinite(value)) return {0.0, NumberError::kNotFinite};
  return {value, NumberError::kNone};
}

std::string DescribeNumberError(NumberError error, std::string_view text) {
  switch (error) {
    case NumberError::kNone:
      return "ok";
    case NumberError::kEmpty:
      return "value is empty";
    case NumberError::kNotANumber:
      return QuoteForMessage(text) + " is not a number";
    case NumberError::kNotFinite:
      return QuoteForMessage(text) + " is not finite";
    case NumberError::kOutOfRange:
      return QuoteForMessage(text) + " is out of the range of a double";
  }
  return "bad number";
}

}  // namespace tagfleet::io
