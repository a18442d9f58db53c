#ifndef TAGFLEET_SERVICES_INVENTORY_TAG_MAP_CSV_H_
#define TAGFLEET_SERVICES_INVENTORY_TAG_MAP_CSV_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "transport/messages.h"

// A tag map as CSV, the mapper's DATA/tags_estimated.csv:
//   epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen[,robot]
// map frame, m and m²; n_reads ≥ 1 detections; last_seen ≥ 0 s; robot optional. Columns are
// found by name (extra columns are ignored), '#' lines and blank lines are skipped.
namespace tagfleet::inventory {

struct TagMapCsvOptions {
  // last_robot of every entry when the file has no robot column ([A-Za-z0-9_.-]{1,64}).
  std::string default_robot = "unknown";
  uint64_t map_version = 1;
};

// Every error names the file, the line and the field. Each EPC at most once (either case).
[[nodiscard]] StatusOr<std::vector<transport::TagMapEntryMsg>> ParseTagMapCsv(
    std::string_view text, const std::string& file_name, const TagMapCsvOptions& options = {});

// With a robot column; numbers in the shortest form that reads back exactly.
std::string FormatTagMapCsv(const std::vector<transport::TagMapEntryMsg>& entries);

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_TAG_MAP_CSV_H_
