#include "io/robot_stream_line.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <utility>

#include "io/json_line.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/value_ranges.h"
#include "slam/core/epc.h"

namespace tagfleet::io {
namespace {

using nlohmann::json;

Status Field(std::string_view field, std::string_view message) {
  return InvalidArgumentError("field \"" + std::string(field) + "\": " + std::string(message));
}

Status Number(const json& object, const char* key, ValueKind kind, double& out) {
  const auto it = object.find(key);
  if (it == object.end()) return Field(key, "missing");
  if (!it->is_number()) return Field(key, std::string("expected a number, got ") + it->type_name());
  out = it->get<double>();
  const std::string range_error = CheckValueRange(out, kind);
  if (!range_error.empty()) return Field(key, range_error);
  return Status::Ok();
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& n : names) joined += (joined.empty() ? "" : ", ") + n;
  return joined;
}

Status ParseReads(const json& object, const std::vector<std::string>& antenna_names,
                  slam::TagDictionary& tags, slam::Fingerprint& fingerprint) {
  const auto reads = object.find("reads");
  if (reads == object.end()) return Field("reads", "missing");
  if (!reads->is_object()) {
    return Field("reads", std::string("expected an object of antennas, got ") + reads->type_name());
  }
  fingerprint.antennas.assign(antenna_names.size(), {});
  for (const auto& [name, counts_json] : reads->items()) {
    const std::string field = "reads." + EscapeForMessage(name, 64);
    const auto at = std::lower_bound(antenna_names.begin(), antenna_names.end(), name);
    if (at == antenna_names.end() || *at != name) {
      return Field(field, "unknown antenna (known: " + JoinNames(antenna_names) + ")");
    }
    if (!counts_json.is_object()) {
      return Field(field,
                   std::string("expected an object of EPC counts, got ") + counts_json.type_name());
    }
    slam::SparseCounts& counts = fingerprint.antennas[at - antenna_names.begin()];
    std::unordered_map<slam::TagIndex, std::string> spelled;
    for (const auto& [epc_text, value] : counts_json.items()) {
      const std::string epc_field = field + "." + EscapeForMessage(epc_text, 64);
      const std::optional<slam::Epc> epc = slam::Epc::Parse(epc_text);
      if (!epc) return Field(epc_field, "not an EPC-96 (24 hex digits)");
      uint32_t count = 0;
      const std::string count_error = ParseCount(value, count);
      if (!count_error.empty()) return Field(epc_field, count_error);
      const slam::TagIndex tag = tags.Intern(*epc);
      auto [it, inserted] = spelled.try_emplace(tag, epc_text);
      if (!inserted) {
        return Field(epc_field, "same EPC as \"" + EscapeForMessage(it->second, 64) +
                                    "\" (EPCs are case-insensitive)");
      }
      if (count > 0) counts.push_back({tag, count});
    }
    slam::Canonicalize(counts);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<StreamRecord> ParseRobotStreamLine(std::string_view line, const std::string& robot,
                                            const std::vector<std::string>& antenna_names,
                                            slam::TagDictionary& tags) {
  if (line.size() > kMaxLineBytes) {
    return InvalidArgumentError("line of " + std::to_string(line.size()) +
                                " bytes is longer than the limit of " +
                                std::to_string(kMaxLineBytes));
  }
  json object;
  std::string duplicate_key;
  const std::string syntax_error = ParseJsonLine(line, object, duplicate_key);
  if (!syntax_error.empty()) return InvalidArgumentError(syntax_error);
  if (!object.is_object()) {
    return InvalidArgumentError(std::string("expected a JSON object, got ") + object.type_name());
  }
  if (!duplicate_key.empty()) {
    return InvalidArgumentError("key " + QuoteForMessage(duplicate_key) +
                                " appears twice in one object");
  }
  if (const auto it = object.find("robot"); it != object.end()) {
    if (!it->is_string() || it->get<std::string>() != robot) {
      return Field("robot",
                   it->dump().substr(0, 80) + " is not this agent's robot \"" + robot + "\"");
    }
  }
  const auto type = object.find("type");
  if (type == object.end()) return Field("type", "missing (\"odometry\" or \"inquiry\")");
  if (!type->is_string()) {
    return Field("type", std::string("expected a string, got ") + type->type_name());
  }
  const std::string& kind = type->get_ref<const std::string&>();
  if (kind == kStreamTypeOdometry) {
    StreamOdometry odometry;
    TAGFLEET_RETURN_IF_ERROR(Number(object, "t", ValueKind::kStamp, odometry.stamp_s));
    TAGFLEET_RETURN_IF_ERROR(Number(object, "x", ValueKind::kCoordinate, odometry.pose.x_m));
    TAGFLEET_RETURN_IF_ERROR(Number(object, "y", ValueKind::kCoordinate, odometry.pose.y_m));
    TAGFLEET_RETURN_IF_ERROR(Number(object, "theta", ValueKind::kAngle, odometry.pose.theta_rad));
    return StreamRecord{odometry};
  }
  if (kind == kStreamTypeInquiry) {
    StreamInquiry inquiry;
    TAGFLEET_RETURN_IF_ERROR(Number(object, "t", ValueKind::kStamp, inquiry.stamp_s));
    TAGFLEET_RETURN_IF_ERROR(ParseReads(object, antenna_names, tags, inquiry.fingerprint));
    return StreamRecord{std::move(inquiry)};
  }
  return Field("type", QuoteForMessage(kind) + " is neither \"odometry\" nor \"inquiry\"");
}

std::string FormatStreamOdometry(double stamp_s, const slam::Pose2& pose) {
  std::string out = "{\"type\":\"odometry\",\"t\":";
  AppendDouble(out, stamp_s);
  out += ",\"x\":";
  AppendDouble(out, pose.x_m);
  out += ",\"y\":";
  AppendDouble(out, pose.y_m);
  out += ",\"theta\":";
  AppendDouble(out, pose.theta_rad);
  out += "}\n";
  return out;
}

std::string FormatStreamInquiry(double stamp_s, const std::vector<std::string>& antenna_names,
                                const slam::Fingerprint& fingerprint,
                                const slam::TagDictionary& tags) {
  std::string out = "{\"type\":\"inquiry\",\"t\":";
  AppendDouble(out, stamp_s);
  out += ",\"reads\":{";
  for (size_t a = 0; a < antenna_names.size(); ++a) {
    if (a > 0) out += ',';
    out += '"' + antenna_names[a] + "\":{";
    if (a < fingerprint.antennas.size()) {
      bool first = true;
      for (const slam::TagCount& c : fingerprint.antennas[a]) {
        if (c.count == 0) continue;
        if (!first) out += ',';
        first = false;
        out += '"' + tags.epc(c.tag).ToString() + "\":" + std::to_string(c.count);
      }
    }
    out += '}';
  }
  out += "}}\n";
  return out;
}

}  // namespace tagfleet::io
