#ifndef TAGFLEET_IO_JSON_LINE_H_
#define TAGFLEET_IO_JSON_LINE_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

// The JSON-per-line pieces shared by rfid.jsonl and the live robot stream
// (docs/live-robots.md), so both accept exactly the same objects and counts.
namespace tagfleet::io {

// Parses one line into `out`. Returns the reason on failure ("invalid JSON: parse error at
// column 5: ...", or nesting deeper than kMaxJsonDepth, refused before anything below is
// built), empty on success. The first key that repeats inside one object goes to
// `duplicate_key`: nlohmann keeps only the last value of a repeated key, which would silently
// drop reads.
std::string ParseJsonLine(std::string_view line, nlohmann::json& out, std::string& duplicate_key);

// A detection count: a non-negative integer that fits 32 bits (integral floats such as 3.0 or
// 1e3 are accepted, since some loggers write every number as a float). Returns the reason on
// failure, empty on success.
std::string ParseCount(const nlohmann::json& value, uint32_t& count);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_JSON_LINE_H_
