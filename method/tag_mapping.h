#ifndef TAGFLEET_METHOD_TAG_MAPPING_H_
#define TAGFLEET_METHOD_TAG_MAPPING_H_

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "io/tag_map_csv.h"
#include "slam/core/odometry.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/site_plan.h"
#include "slam/tagmap/tag_map.h"

namespace tagfleet::method {

// Learns the detection model from a training dataset with ground truth and tags.csv.
[[nodiscard]] StatusOr<slam::DetectionModel> TrainDetectionModel(
    const io::Dataset& training, const slam::DetectionModelOptions& options = {});

// Tag positions along `trajectories` (per robot, map frame; nodes at the inquiry stamps, poses
// interpolated). Rows sorted by EPC. `progress` as slam::TagMap::Recompute's.
[[nodiscard]] StatusOr<std::vector<io::TagMapRow>> MapTags(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories,
    const slam::DetectionModel& model, const slam::TagMapOptions& options = {},
    const std::function<void(size_t done, size_t total)>& progress = nullptr);

// Converts a tag map's entries to rows (EPCs from `tags`, robot names from `robots`).
std::vector<io::TagMapRow> TagRows(const slam::TagMap& map, const slam::TagDictionary& tags,
                                   const std::vector<std::string>& robots);

struct TagErrorMetrics {
  size_t num_estimated = 0;
  size_t num_compared = 0;   // Estimated tags that tags.csv knows.
  size_t num_true_tags = 0;  // Rows of tags.csv.
  double mean_m = 0.0, median_m = 0.0, p90_m = 0.0, max_m = 0.0;
  // Share of compared tags whose true position lies inside their 95 % ellipse
  // (Mahalanobis² ≤ 5.991, the chi-square(2) 0.95 quantile).
  double inside_95 = 0.0;
  size_t multimodal = 0;
};

// Compares rows with tags.csv after moving them by `map_to_truth` (the rigid alignment of the
// trajectory the tags were mapped along, since an estimated map's frame is arbitrary).
TagErrorMetrics EvaluateTags(const std::vector<io::TagMapRow>& rows, const io::Dataset& dataset,
                             const slam::Pose2& map_to_truth = slam::Pose2());

// The one rigid motion that best maps all robots' `trajectories` onto the dataset's ground truth
// at the inquiry stamps, or nullopt without ground truth.
std::optional<slam::Pose2> JointAlignment(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_TAG_MAPPING_H_
