#ifndef TAGFLEET_IO_TAGS_CSV_H_
#define TAGFLEET_IO_TAGS_CSV_H_

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::io {

// tags.csv: epc,x,y (map frame, m). Each EPC once (case-insensitive); EPCs are interned into
// `tags` in file order.
[[nodiscard]] StatusOr<std::vector<TagTruth>> ParseTagsCsv(std::string_view text,
                                                           const std::string& file_name,
                                                           slam::TagDictionary& tags);
std::string FormatTagsCsv(const std::vector<TagTruth>& tags);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TAGS_CSV_H_
