#include "io/layout_csv.h"

#include "common/identifier.h"
#include "io/csv_reader.h"
#include "io/number_format.h"
#include "io/parse_error.h"

namespace tagfleet::io {
namespace {

enum Column : size_t { kKind, kX0, kY0, kX1, kY1 };

}  // namespace

StatusOr<std::vector<LayoutRect>> ParseLayoutCsv(std::string_view text,
                                                 const std::string& file_name) {
  CsvReader reader(text, file_name);
  TAGFLEET_RETURN_IF_ERROR(reader.ReadHeader({"kind", "x0", "y0", "x1", "y1"}));
  std::vector<LayoutRect> layout;
  while (true) {
    TAGFLEET_ASSIGN_OR_RETURN(bool more, reader.NextRow());
    if (!more) break;
    LayoutRect rect;
    rect.kind = reader.Field(kKind);
    if (!IsValidId(rect.kind, IdKind::kName)) {
      return reader.Error(
          kKind, QuoteForMessage(rect.kind) + " is not a layout kind ([A-Za-z0-9_.-]{1,64})");
    }
    double* targets[] = {&rect.x0_m, &rect.y0_m, &rect.x1_m, &rect.y1_m};
    for (size_t c = kX0; c <= kY1; ++c) {
      TAGFLEET_ASSIGN_OR_RETURN(*targets[c - kX0], reader.RangedDouble(c, ValueKind::kCoordinate));
    }
    layout.push_back(std::move(rect));
  }
  return layout;
}

std::string FormatLayoutCsv(const std::vector<LayoutRect>& layout) {
  std::string out = "kind,x0,y0,x1,y1\n";
  for (const auto& r : layout) {
    out += r.kind;
    for (double v : {r.x0_m, r.y0_m, r.x1_m, r.y1_m}) {
      out += ',';
      AppendDouble(out, v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace tagfleet::io
