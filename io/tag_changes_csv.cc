#include "io/tag_changes_csv.h"

#include <optional>

#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/tag_truth_at.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kStamp, kEpc, kChange, kX, kY };

}  // namespace

StatusOr<std::vector<TagChangeTruth>> ParseTagChangesCsv(std::string_view text,
                                                         const std::string& file_name,
                                                         const std::vector<TagTruth>& initial,
                                                         slam::TagDictionary& tags) {
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader({"stamp_s", "epc", "change", "x_m", "y_m"}));
  TagChangeChecker checker(initial);
  std::vector<TagChangeTruth> changes;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(bool more, reader.NextRow());
    if (!more) break;
    TagChangeTruth c;
    TAGFLEET_ASSIGN_OR_RETURN(c.stamp_s, reader.RangedDouble(kStamp, ValueKind::kStamp));
    const std::optional<slam::Epc> epc = slam::Epc::Parse(reader.Field(kEpc));
    if (!epc) {
      return reader.Error(
          kEpc, QuoteForMessage(reader.Field(kEpc)) + " is not an EPC-96 (24 hex digits)");
    }
    c.epc = *epc;
    const std::optional<slam::TagChangeKind> kind = slam::ParseTagChangeKind(reader.Field(kChange));
    if (!kind) {
      return reader.Error(kChange, QuoteForMessage(reader.Field(kChange)) + " is not " +
                                       slam::TagChangeKindNames());
    }
    c.kind = *kind;
    TAGFLEET_ASSIGN_OR_RETURN(c.x_m, reader.RangedDouble(kX, ValueKind::kCoordinate));
    TAGFLEET_ASSIGN_OR_RETURN(c.y_m, reader.RangedDouble(kY, ValueKind::kCoordinate));
    if (const auto problem = checker.Apply(c)) {
      const size_t column = problem->field == "stamp_s" ? kStamp : kEpc;
      return reader.Error(column, problem->message);
    }
    tags.Intern(c.epc);
    changes.push_back(c);
  }
  return changes;
}

std::string FormatTagChangesCsv(const std::vector<TagChangeTruth>& changes) {
  std::string out = "stamp_s,epc,change,x_m,y_m\n";
  for (const TagChangeTruth& c : changes) {
    AppendDouble(out, c.stamp_s);
    out += ',';
    out += c.epc.ToString();
    out += ',';
    out += slam::TagChangeKindName(c.kind);
    out += ',';
    AppendDouble(out, c.x_m);
    out += ',';
    AppendDouble(out, c.y_m);
    out += '\n';
  }
  return out;
}

}  // namespace tagfleet::io
