// Dataset CSV files (docs/dataset-format.md): odometry/ground truth, tags, layout and tag
// changes, one parser each over the same bytes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/layout_csv.h"
#include "io/pose_csv.h"
#include "io/tag_changes_csv.h"
#include "io/tags_csv.h"
#include "slam/core/tag_dictionary.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<int> lines;
  (void)tagfleet::io::ParsePoseCsv(text, "odometry.csv", &lines);
  tagfleet::slam::TagDictionary tags;
  const auto truth = tagfleet::io::ParseTagsCsv(text, "tags.csv", tags);
  (void)tagfleet::io::ParseLayoutCsv(text, "layout.csv");
  (void)tagfleet::io::ParseTagChangesCsv(
      text, "tag_changes.csv", truth.ok() ? *truth : std::vector<tagfleet::io::TagTruth>{}, tags);
  return 0;
}
