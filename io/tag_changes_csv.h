#ifndef TAGFLEET_IO_TAG_CHANGES_CSV_H_
#define TAGFLEET_IO_TAG_CHANGES_CSV_H_

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::io {

// tag_changes.csv: stamp_s,epc,change,x_m,y_m, one row per change of the inventory in time
// order; `change` is a slam::TagChangeKind name and x_m, y_m the tag's new position (moved), its
// position (appeared) or where it was (missing). Every row must fit the tags present at that time,
// starting from `initial` (tags.csv; TagChangeChecker). EPCs are interned into `tags` in file
// order, so appeared tags follow those of tags.csv.
[[nodiscard]] StatusOr<std::vector<TagChangeTruth>> ParseTagChangesCsv(
    std::string_view text, const std::string& file_name, const std::vector<TagTruth>& initial,
    slam::TagDictionary& tags);
std::string FormatTagChangesCsv(const std::vector<TagChangeTruth>& changes);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TAG_CHANGES_CSV_H_
