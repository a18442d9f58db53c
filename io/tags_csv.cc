#include "io/tags_csv.h"

#include <unordered_map>

#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kEpc, kX, kY };

}  // namespace

StatusOr<std::vector<TagTruth>> ParseTagsCsv(std::string_view text, const std::string& file_name,
                                             slam::TagDictionary& tags) {
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader({"epc", "x", "y"}));
  std::vector<TagTruth> truth;
  std::unordered_map<slam::Epc, int, slam::EpcHash> first_line;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(bool more, reader.NextRow());
    if (!more) break;
    const std::optional<slam::Epc> epc = slam::Epc::Parse(reader.Field(kEpc));
    if (!epc) {
      return reader.Error(
          kEpc, QuoteForMessage(reader.Field(kEpc)) + " is not an EPC-96 (24 hex digits)");
    }
    auto [it, inserted] = first_line.try_emplace(*epc, reader.line());
    if (!inserted) {
      return reader.Error(kEpc, "EPC " + epc->ToString() + " already listed on line " +
                                    std::to_string(it->second) + " (EPCs are case-insensitive)");
    }
    TagTruth tag;
    tag.epc = *epc;
    TAGFLEET_ASSIGN_OR_RETURN(tag.x_m, reader.RangedDouble(kX, ValueKind::kCoordinate));
    TAGFLEET_ASSIGN_OR_RETURN(tag.y_m, reader.RangedDouble(kY, ValueKind::kCoordinate));
    tags.Intern(tag.epc);
    truth.push_back(tag);
  }
  return truth;
}

std::string FormatTagsCsv(const std::vector<TagTruth>& tags) {
  std::string out = "epc,x,y\n";
  for (const auto& t : tags) {
    out += t.epc.ToString();
    out += ',';
    AppendDouble(out, t.x_m);
    out += ',';
    AppendDouble(out, t.y_m);
    out += '\n';
  }
  return out;
}

}  // namespace tagfleet::io
