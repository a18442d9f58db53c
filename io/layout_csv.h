#ifndef TAGFLEET_IO_LAYOUT_CSV_H_
#define TAGFLEET_IO_LAYOUT_CSV_H_

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"

namespace tagfleet::io {

// layout.csv: kind,x0,y0,x1,y1 (map frame, m), one axis-aligned rectangle per row between the
// corners (x0,y0) and (x1,y1) in any order; kind is an identifier such as rack, shelf or wall.
[[nodiscard]] StatusOr<std::vector<LayoutRect>> ParseLayoutCsv(std::string_view text,
                                                               const std::string& file_name);
std::string FormatLayoutCsv(const std::vector<LayoutRect>& layout);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_LAYOUT_CSV_H_
