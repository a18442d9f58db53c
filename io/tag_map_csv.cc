#include "io/tag_map_csv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "common/identifier.h"
#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/text_file.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kEpc, kX, kY, kCovXx, kCovXy, kCovYy, kReads, kLastSeen };
constexpr size_t kNone = ~size_t{0};

const std::vector<std::string> kColumns = {"epc",    "x",      "y",       "cov_xx",
                                           "cov_xy", "cov_yy", "n_reads", "last_seen"};

std::vector<std::string> HeaderFields(std::string_view text) {
  LineCursor cursor(text);
  std::vector<std::string> fields;
  if (!cursor.NextContentLine() || !SplitCsvLine(cursor.line(), fields).empty()) return {};
  return fields;
}

}  // namespace

StatusOr<std::vector<TagMapRow>> ParseTagMapCsv(std::string_view text, const std::string& file_name,
                                                const TagMapCsvOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(
      CheckId(options.default_robot, IdKind::kRobot).WithContext("default robot"));
  const std::vector<std::string> header = HeaderFields(text);
  auto has = [&](const std::string& name) {
    return std::find(header.begin(), header.end(), name) != header.end();
  };
  // The optional columns, when present, follow the required ones in the reader's indices.
  std::vector<std::string> columns = kColumns;
  const size_t robot = has("robot") ? columns.size() : kNone;
  if (robot != kNone) columns.push_back("robot");
  const size_t modes = has("modes") ? columns.size() : kNone;
  if (modes != kNone) columns.push_back("modes");
  const size_t state = has("state") ? columns.size() : kNone;
  if (state != kNone) columns.push_back("state");
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader(columns));

  std::vector<TagMapRow> rows;
  std::unordered_map<slam::Epc, int, slam::EpcHash> first_line;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(const bool more, reader.NextRow());
    if (!more) break;
    TagMapRow e;
    const std::optional<slam::Epc> epc = slam::Epc::Parse(reader.Field(kEpc));
    if (!epc) {
      return reader.Error(
          kEpc, QuoteForMessage(reader.Field(kEpc)) + " is not an EPC-96 (24 hex digits)");
    }
    const auto [it, inserted] = first_line.try_emplace(*epc, reader.line());
    if (!inserted) {
      return reader.Error(kEpc, "EPC " + epc->ToString() + " already listed on line " +
                                    std::to_string(it->second) + " (EPCs are case-insensitive)");
    }
    e.epc = *epc;
    double* const numbers[] = {&e.x_m, &e.y_m, &e.cov_xx_m2, &e.cov_xy_m2, &e.cov_yy_m2};
    for (size_t c = kX; c <= kCovYy; ++c) {
      TAGFLEET_ASSIGN_OR_RETURN(*numbers[c - kX], reader.FiniteDouble(c));
    }
    for (size_t c : {kX, kY}) {
      if (std::abs(*numbers[c - kX]) > 1.0e6) {
        return reader.Error(c, "coordinate beyond ±1e6 m of the map origin");
      }
    }
    if (e.cov_xx_m2 < 0.0 || e.cov_yy_m2 < 0.0) {
      return reader.Error(e.cov_xx_m2 < 0.0 ? kCovXx : kCovYy, "variance is negative");
    }
    // Positive semi-definite, with the slack the transport allows for rounding.
    const double slack = 1e-9 * std::max(1.0, e.cov_xx_m2 * e.cov_yy_m2);
    if (e.cov_xx_m2 * e.cov_yy_m2 - e.cov_xy_m2 * e.cov_xy_m2 < -slack) {
      return reader.Error(kCovXy,
                          "covariance is not positive semi-definite (cov_xy² > "
                          "cov_xx·cov_yy)");
    }
    TAGFLEET_ASSIGN_OR_RETURN(const double reads, reader.FiniteDouble(kReads));
    if (reads < 1.0 || reads > std::numeric_limits<uint32_t>::max() || std::floor(reads) != reads) {
      return reader.Error(kReads, "must be a whole number of detections, at least 1");
    }
    e.n_reads = static_cast<int64_t>(reads);
    TAGFLEET_ASSIGN_OR_RETURN(e.last_seen_s, reader.FiniteDouble(kLastSeen));
    if (e.last_seen_s < 0.0) return reader.Error(kLastSeen, "stamp is negative");
    e.last_robot = robot != kNone ? reader.Field(robot) : options.default_robot;
    if (!IsValidId(e.last_robot, IdKind::kRobot)) {
      return reader.Error(robot, QuoteForMessage(e.last_robot) + " is not a robot id (" +
                                     IdRule(IdKind::kRobot) + ")");
    }
    if (modes != kNone) {
      TAGFLEET_ASSIGN_OR_RETURN(const double n, reader.FiniteDouble(modes));
      if (n < 1.0 || n > 1000.0 || std::floor(n) != n) {
        return reader.Error(modes, "must be a whole number of modes, 1 to 1000");
      }
      e.num_modes = static_cast<int>(n);
    }
    if (state != kNone) {
      const std::optional<slam::TagState> parsed = slam::ParseTagState(reader.Field(state));
      if (!parsed) {
        return reader.Error(state, QuoteForMessage(reader.Field(state)) + " is not a tag state (" +
                                       slam::TagStateNames() + ")");
      }
      e.state = *parsed;
    }
    rows.push_back(std::move(e));
  }
  return rows;
}

StatusOr<std::vector<TagMapRow>> ReadTagMapCsv(const std::filesystem::path& path,
                                               const TagMapCsvOptions& options) {
  TAGFLEET_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  return ParseTagMapCsv(text, path.string(), options);
}

std::string FormatTagMapCsv(const std::vector<TagMapRow>& rows) {
  std::string out = "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state\n";
  for (const TagMapRow& r : rows) {
    out += r.epc.ToString();
    for (double v : {r.x_m, r.y_m, r.cov_xx_m2, r.cov_xy_m2, r.cov_yy_m2}) {
      out += ',';
      AppendDouble(out, v);
    }
    out += ',' + std::to_string(r.n_reads) + ',';
    AppendDouble(out, r.last_seen_s);
    out += ',' + r.last_robot + ',' + std::to_string(r.num_modes) + ',' +
           slam::TagStateName(r.state) + '\n';
  }
  return out;
}

Status WriteTagMapCsv(const std::filesystem::path& path, const std::vector<TagMapRow>& rows) {
  return WriteTextFileAtomically(path, FormatTagMapCsv(rows));
}

}  // namespace tagfleet::io
