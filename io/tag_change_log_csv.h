#ifndef TAGFLEET_IO_TAG_CHANGE_LOG_CSV_H_
#define TAGFLEET_IO_TAG_CHANGE_LOG_CSV_H_

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/epc.h"
#include "slam/core/tag_change.h"

// The changes a tag map detected, as CSV (tag_changes_estimated.csv of `tagfleet map-tags
// --round`):
//   seq,detected_s,change_s,epc,change,old_x,old_y,new_x,new_y
// fleet-clock seconds, map frame m; `change` a slam::TagChangeKind name; old_x, old_y empty for
// `appeared`, new_x, new_y empty for `missing` (slam::HasOldPosition, HasNewPosition). Rows in
// detection order.
namespace tagfleet::io {

inline constexpr char kTagChangeLogHeader[] =
    "seq,detected_s,change_s,epc,change,old_x,old_y,new_x,new_y";

struct TagChangeLogRow {
  slam::Epc epc;
  slam::TagChange change;  // change.tag is not written.
};

std::string FormatTagChangeLogCsv(const std::vector<TagChangeLogRow>& rows);
[[nodiscard]] Status WriteTagChangeLogCsv(const std::filesystem::path& path,
                                          const std::vector<TagChangeLogRow>& rows);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TAG_CHANGE_LOG_CSV_H_
