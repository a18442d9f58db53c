#include "services/inventory/tag_map_csv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "services/inventory/id_syntax.h"
#include "slam/core/epc.h"

namespace tagfleet::inventory {
namespace {

enum Column : size_t { kEpc, kX, kY, kCovXx, kCovXy, kCovYy, kReads, kLastSeen, kRobot };

const std::vector<std::string> kColumns = {"epc",    "x",       "y",         "cov_xx", "cov_xy",
                                           "cov_yy", "n_reads", "last_seen", "robot"};

bool HasColumn(std::string_view text, const std::string& name) {
  io::LineCursor cursor(text);
  if (!cursor.NextContentLine()) return false;
  std::vector<std::string> fields;
  if (!io::SplitCsvLine(cursor.line(), fields).empty()) return false;
  return std::find(fields.begin(), fields.end(), name) != fields.end();
}

}  // namespace

StatusOr<std::vector<transport::TagMapEntryMsg>> ParseTagMapCsv(std::string_view text,
                                                                const std::string& file_name,
                                                                const TagMapCsvOptions& options) {
  if (!IsValidId(options.default_robot)) {
    return InvalidArgumentError("default robot '" + options.default_robot +
                                "' must be 1-64 of A-Z a-z 0-9 _ . -");
  }
  const bool with_robot = HasColumn(text, "robot");
  std::vector<std::string> columns = kColumns;
  if (!with_robot) columns.pop_back();
  io::CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader(columns));

  std::vector<transport::TagMapEntryMsg> entries;
  std::unordered_map<slam::Epc, int, slam::EpcHash> first_line;
  while (true) {
    StatusOr<bool> more = reader.NextRow();
    if (!more.ok()) return more.status();
    if (!*more) break;
    transport::TagMapEntryMsg e;
    const std::optional<slam::Epc> epc = slam::Epc::Parse(reader.Field(kEpc));
    if (!epc) {
      return reader.Error(
          kEpc, io::QuoteForMessage(reader.Field(kEpc)) + " is not an EPC-96 (24 hex digits)");
    }
    const auto [it, inserted] = first_line.try_emplace(*epc, reader.line());
    if (!inserted) {
      return reader.Error(kEpc, "EPC " + epc->ToString() + " already listed on line " +
                                    std::to_string(it->second) + " (EPCs are case-insensitive)");
    }
    e.epc = *epc;
    double* const numbers[] = {&e.x_m, &e.y_m, &e.cov_xx_m2, &e.cov_xy_m2, &e.cov_yy_m2};
    for (size_t c = kX; c <= kCovYy; ++c) {
      StatusOr<double> v = reader.FiniteDouble(c);
      if (!v.ok()) return v.status();
      *numbers[c - kX] = *v;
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
    StatusOr<double> reads = reader.FiniteDouble(kReads);
    if (!reads.ok()) return reads.status();
    if (*reads < 1.0 || *reads > std::numeric_limits<uint32_t>::max() ||
        std::floor(*reads) != *reads) {
      return reader.Error(kReads, "must be a whole number of detections, at least 1");
    }
    e.n_reads = static_cast<uint32_t>(*reads);
    StatusOr<double> last_seen = reader.FiniteDouble(kLastSeen);
    if (!last_seen.ok()) return last_seen.status();
    if (*last_seen < 0.0) return reader.Error(kLastSeen, "stamp is negative");
    e.last_seen_s = *last_seen;
    e.last_robot = with_robot ? reader.Field(kRobot) : options.default_robot;
    if (!IsValidId(e.last_robot)) {
      return reader.Error(kRobot, io::QuoteForMessage(e.last_robot) +
                                      " is not a robot id (1-64 of A-Z a-z 0-9 _ . -)");
    }
    e.map_version = options.map_version;
    entries.push_back(std::move(e));
  }
  return entries;
}

std::string FormatTagMapCsv(const std::vector<transport::TagMapEntryMsg>& entries) {
  std::string out = "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot\n";
  for (const transport::TagMapEntryMsg& e : entries) {
    out += e.epc.ToString();
    for (double v : {e.x_m, e.y_m, e.cov_xx_m2, e.cov_xy_m2, e.cov_yy_m2}) {
      out += ',';
      io::AppendDouble(out, v);
    }
    out += ',' + std::to_string(e.n_reads) + ',';
    io::AppendDouble(out, e.last_seen_s);
    out += ',' + e.last_robot + '\n';
  }
  return out;
}

}  // namespace tagfleet::inventory
