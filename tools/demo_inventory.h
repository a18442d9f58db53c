#ifndef TAGFLEET_TOOLS_DEMO_INVENTORY_H_
#define TAGFLEET_TOOLS_DEMO_INVENTORY_H_

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "method/tag_mapping.h"
#include "slam/core/pose2.h"
#include "transport/messages.h"

namespace tagfleet::tools {

// One inventory answer of the demo next to the simulator's truth.
struct DemoQueryCheck {
  std::string query;  // e.g. "where 30F4...": what was asked
  transport::TagMapEntryMsg answer;
  double truth_x_m = 0.0, truth_y_m = 0.0;  // In the map frame.
  double error_m = 0.0;
  double radius95_m = 0.0;
  bool inside() const { return error_m <= radius95_m; }
};

// The mapper's tags_estimated.csv.
[[nodiscard]] StatusOr<std::vector<transport::TagMapEntryMsg>> ReadTagMap(
    const std::filesystem::path& tags_csv);

// The tags the demo asks for: the `best` most-read tags and `median` tags of median reads, in
// that order.
std::vector<transport::TagMapEntryMsg> PickDemoTags(std::vector<transport::TagMapEntryMsg> all,
                                                    size_t best, size_t median);

// Compares an answer with the dataset's tags.csv; `truth_to_map` brings the truth into the map
// frame (the inverse of the estimate's joint alignment). NotFound if the EPC is not in tags.csv.
[[nodiscard]] StatusOr<DemoQueryCheck> CheckAgainstTruth(const std::string& query,
                                                         const transport::TagMapEntryMsg& answer,
                                                         const io::Dataset& dataset,
                                                         const slam::Pose2& truth_to_map);

// The whole tag map against tags.csv (method::EvaluateTags: error statistics and the share inside
// the 95 % ellipse), the map moved by `map_to_truth`.
method::TagErrorMetrics CompareTagMap(const std::vector<transport::TagMapEntryMsg>& entries,
                                      const io::Dataset& dataset, const slam::Pose2& map_to_truth);

}  // namespace tagfleet::tools

#endif  // TAGFLEET_TOOLS_DEMO_INVENTORY_H_
