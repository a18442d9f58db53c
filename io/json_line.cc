#include "io/json_line.h"

#include <cmath>
#include <limits>
#include <unordered_set>
#include <vector>

#include "io/parse_error.h"
#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

using nlohmann::json;

// Thrown from the parser callback to stop at the first value nested deeper than kMaxJsonDepth,
// before the parser has built (or allocated) anything below it.
struct TooDeep {};

}  // namespace

std::string ParseJsonLine(std::string_view line, json& out, std::string& duplicate_key) {
  std::vector<std::unordered_set<std::string>> open_objects;
  const json::parser_callback_t on_event = [&](int depth, json::parse_event_t event, json& parsed) {
    if (depth > kMaxJsonDepth) throw TooDeep{};
    switch (event) {
      case json::parse_event_t::object_start:
        open_objects.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!open_objects.empty()) open_objects.pop_back();
        break;
      case json::parse_event_t::key:
        if (!open_objects.empty() && parsed.is_string() && duplicate_key.empty() &&
            !open_objects.back().insert(parsed.get<std::string>()).second) {
          duplicate_key = parsed.get<std::string>();
        }
        break;
      default:
        break;
    }
    return true;
  };
  try {
    out = json::parse(line.begin(), line.end(), on_event);
  } catch (const TooDeep&) {
    return "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
           " levels (an inquiry needs 3)";
  } catch (const json::exception& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 5: ..." -> "column 5: ...".
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    const std::string kLine1 = "at line 1, column";
    const size_t at = what.find(kLine1);
    if (at != std::string::npos) what.replace(at, kLine1.size(), "at column");
    // The parser quotes the bytes it stopped at; keep them from reaching a terminal raw.
    return "invalid JSON: " + EscapeForMessage(what, 200);
  }
  return {};
}

std::string ParseCount(const json& value, uint32_t& count) {
  constexpr uint64_t kMax = std::numeric_limits<uint32_t>::max();
  if (value.is_number_unsigned()) {
    const uint64_t v = value.get<uint64_t>();
    if (v > kMax) return "count " + value.dump() + " is too large (at most 4294967295)";
    count = static_cast<uint32_t>(v);
    return {};
  }
  if (value.is_number_integer()) {
    const int64_t v = value.get<int64_t>();
    if (v < 0) return "count " + value.dump() + " is negative";
    if (static_cast<uint64_t>(v) > kMax) {
      return "count " + value.dump() + " is too large (at most 4294967295)";
    }
    count = static_cast<uint32_t>(v);
    return {};
  }
  if (value.is_number_float()) {
    const double v = value.get<double>();
    if (!std::isfinite(v)) return "count is not finite";
    if (v < 0) return "count " + value.dump() + " is negative";
    if (std::floor(v) != v) return "count " + value.dump() + " is not an integer";
    if (v > static_cast<double>(kMax)) {
      return "count " + value.dump() + " is too large (at most 4294967295)";
    }
    count = static_cast<uint32_t>(v);
    return {};
  }
  return "count must be a non-negative integer, got " + std::string(value.type_name());
}

}  // namespace tagfleet::io
