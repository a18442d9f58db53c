#include "io/rfid_jsonl.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "common/identifier.h"
#include "io/json_line.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/text_file.h"
#include "io/value_ranges.h"
#include "slam/core/epc.h"

namespace tagfleet::io {
namespace {

using nlohmann::json;

struct LastStamp {
  double stamp_s;
  int line;
};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined = "{";
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) joined += ',';
    joined += names[i];
  }
  return joined + "}";
}

class LineParser {
 public:
  LineParser(const std::string& file_name, slam::TagDictionary& tags, RfidLog& log)
      : file_name_(file_name), tags_(tags), log_(log) {}

  Status Parse(std::string_view text, int line) {
    line_ = line;
    TAGFLEET_RETURN_IF_ERROR(CheckLineLength(file_name_, line_, text));
    json object;
    std::string duplicate_key;
    const std::string syntax_error = ParseJsonLine(text, object, duplicate_key);
    if (!syntax_error.empty()) return LineError(file_name_, line_, syntax_error);
    if (!object.is_object()) {
      return LineError(file_name_, line_,
                       std::string("expected a JSON object, got ") + object.type_name());
    }
    if (!duplicate_key.empty()) {
      return LineError(file_name_, line_,
                       "key " + QuoteForMessage(duplicate_key) + " appears twice in one object");
    }
    slam::Inquiry inquiry;
    TAGFLEET_RETURN_IF_ERROR(ParseRobot(object, inquiry.robot));
    TAGFLEET_RETURN_IF_ERROR(ParseStamp(object, inquiry.robot, inquiry.stamp_s));
    TAGFLEET_RETURN_IF_ERROR(ParseReads(object, inquiry.fingerprint));
    log_.inquiries.push_back(std::move(inquiry));
    log_.lines.push_back(line_);
    return Status::Ok();
  }

 private:
  Status Error(std::string_view field, std::string_view message) const {
    return FieldError(file_name_, line_, field, message);
  }

  Status ParseRobot(const json& object, std::string& robot) const {
    const auto it = object.find("robot");
    if (it == object.end()) return Error("robot", "missing");
    if (!it->is_string()) {
      return Error("robot", std::string("expected a string, got ") + it->type_name());
    }
    robot = it->get<std::string>();
    if (!IsValidId(robot, IdKind::kRobot)) {
      return Error("robot", QuoteForMessage(robot) + " is not a robot id ([A-Za-z0-9_.-]{1,64})");
    }
    return Status::Ok();
  }

  Status ParseStamp(const json& object, const std::string& robot, double& stamp_s) {
    const auto it = object.find("t");
    if (it == object.end()) return Error("t", "missing");
    if (!it->is_number()) {
      return Error("t", std::string("expected a number, got ") + it->type_name());
    }
    stamp_s = it->get<double>();
    const std::string range_error = CheckValueRange(stamp_s, ValueKind::kStamp);
    if (!range_error.empty()) return Error("t", range_error);
    auto [last, first] = last_stamp_.try_emplace(robot, LastStamp{stamp_s, line_});
    if (!first) {
      if (stamp_s <= last->second.stamp_s) {
        return Error("t", FormatDouble(stamp_s) +
                              (stamp_s == last->second.stamp_s ? " repeats" : " is before") +
                              " the previous stamp " + FormatDouble(last->second.stamp_s) +
                              " of robot \"" + robot + "\" (line " +
                              std::to_string(last->second.line) +
                              "); time must strictly increase per robot");
      }
      last->second = LastStamp{stamp_s, line_};
    }
    return Status::Ok();
  }

  Status ParseReads(const json& object, slam::Fingerprint& fingerprint) {
    const auto reads = object.find("reads");
    if (reads == object.end()) return Error("reads", "missing");
    if (!reads->is_object()) {
      return Error("reads",
                   std::string("expected an object of antennas, got ") + reads->type_name());
    }
    if (reads->empty()) return Error("reads", "no antenna (list every antenna, also when empty)");
    std::vector<std::string> names;
    for (const auto& [name, counts] : reads->items()) {
      if (!IsValidId(name, IdKind::kAntenna)) {
        return Error("reads", QuoteForMessage(name) + " is not an antenna name (" +
                                  IdRule(IdKind::kAntenna) + ", the wire's bound)");
      }
      names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    if (log_.inquiries.empty()) {
      log_.antenna_names = names;
      first_line_ = line_;
    } else if (names != log_.antenna_names) {
      return Error("reads", "antennas " + JoinNames(names) + " differ from " +
                                JoinNames(log_.antenna_names) + " of the first inquiry (line " +
                                std::to_string(first_line_) +
                                "); all robots of a dataset share one antenna set");
    }
    fingerprint.antennas.assign(names.size(), {});
    for (size_t a = 0; a < names.size(); ++a) {
      TAGFLEET_RETURN_IF_ERROR(
          ParseAntenna(names[a], reads->at(names[a]), fingerprint.antennas[a]));
    }
    return Status::Ok();
  }

  Status ParseAntenna(const std::string& antenna, const json& counts_json,
                      slam::SparseCounts& counts) {
    const std::string field = "reads." + antenna;
    if (!counts_json.is_object()) {
      return Error(field,
                   std::string("expected an object of EPC counts, got ") + counts_json.type_name());
    }
    std::unordered_map<slam::TagIndex, std::string> spelled;
    for (const auto& [epc_text, value] : counts_json.items()) {
      const std::string epc_field = field + "." + epc_text;
      const std::optional<slam::Epc> epc = slam::Epc::Parse(epc_text);
      if (!epc) {
        return Error(QuoteForMessageBody(epc_field),
                     QuoteForMessage(epc_text) + " is not an EPC-96 (24 hex digits)");
      }
      uint32_t count = 0;
      const std::string count_error = ParseCount(value, count);
      if (!count_error.empty()) return Error(epc_field, count_error);
      const slam::TagIndex tag = tags_.Intern(*epc);
      auto [it, inserted] = spelled.try_emplace(tag, epc_text);
      if (!inserted) {
        return Error(epc_field, "same EPC as \"" + it->second + "\" (EPCs are case-insensitive)");
      }
      if (count > 0) counts.push_back({tag, count});
    }
    slam::Canonicalize(counts);
    return Status::Ok();
  }

  // Field names go inside quotes in messages; keep odd bytes of a malformed EPC readable.
  static std::string QuoteForMessageBody(const std::string& field) {
    const std::string quoted = QuoteForMessage(field);
    return quoted.substr(1, quoted.size() - 2);
  }

  const std::string& file_name_;
  slam::TagDictionary& tags_;
  RfidLog& log_;
  int line_ = 0;
  int first_line_ = 0;
  std::unordered_map<std::string, LastStamp> last_stamp_;
};

}  // namespace

StatusOr<RfidLog> ParseRfidJsonl(std::string_view text, const std::string& file_name,
                                 slam::TagDictionary& tags) {
  RfidLog log;
  LineParser parser(file_name, tags, log);
  LineCursor cursor(text);
  while (cursor.NextContentLine()) {
    TAGFLEET_RETURN_IF_ERROR(parser.Parse(cursor.line(), cursor.line_number()));
  }
  return log;
}

std::string FormatRfidJsonl(const std::vector<std::string>& antenna_names,
                            const std::vector<slam::Inquiry>& inquiries,
                            const slam::TagDictionary& tags) {
  std::string out;
  std::vector<std::pair<std::string, uint64_t>> reads;
  for (const auto& inquiry : inquiries) {
    out += "{\"robot\":\"";
    out += inquiry.robot;
    out += "\",\"t\":";
    AppendDouble(out, inquiry.stamp_s);
    out += ",\"reads\":{";
    for (size_t a = 0; a < antenna_names.size(); ++a) {
      if (a > 0) out += ',';
      out += '"';
      out += antenna_names[a];
      out += "\":{";
      reads.clear();
      if (a < inquiry.fingerprint.antennas.size()) {
        for (const auto& c : inquiry.fingerprint.antennas[a]) {
          if (c.count > 0) reads.emplace_back(tags.epc(c.tag).ToString(), c.count);
        }
      }
      std::sort(reads.begin(), reads.end());
      size_t written = 0;
      for (size_t i = 0; i < reads.size(); ++i) {
        uint64_t count = reads[i].second;
        while (i + 1 < reads.size() && reads[i + 1].first == reads[i].first) {
          count += reads[++i].second;
        }
        if (written++ > 0) out += ',';
        out += '"';
        out += reads[i].first;
        out += "\":";
        out += std::to_string(count);
      }
      out += '}';
    }
    out += "}}\n";
  }
  return out;
}

}  // namespace tagfleet::io
