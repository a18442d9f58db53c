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
#include "io/tag_change_log_csv.h"
#include "io/tag_map_csv.h"
#include "slam/core/odometry.h"
#include "slam/loop_closure/motion_model.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/site_plan.h"
#include "slam/tagmap/tag_map.h"
#include "slam/tagmap/trajectory_variance.h"

namespace tagfleet::method {

// Learns the detection model from a training dataset with ground truth and tags.csv.
[[nodiscard]] StatusOr<slam::DetectionModel> TrainDetectionModel(
    const io::Dataset& training, const slam::DetectionModelOptions& options = {});

// The covariance scale derived from a training drive's own tags (slam::FitCovarianceScale) by
// leave-one-segment-out: each robot's ground-truth path is cut into segments of about
// `segment_m`; each segment's inquiries alone map the tags they detect, along ground truth
// (`map_options`, covariance scale 1), with a detection model trained (`options`) on the other
// segments only. A segment reads the tags as a working route does (the whole training drive passes
// every tag closely and often), and its grid never saw its inquiries. `scale` puts 95 % of the
// pooled mapped tags (one per tag and segment) inside their 95 % ellipse.
struct CovarianceScaleFit {
  double scale = 0.0;
  size_t tags = 0;  // Mapped (tag, segment) pairs the scale was fitted to.
  int segments = 0;
  double inside_unscaled = 0.0;  // Their share inside the 95 % ellipse at scale 1.
};

// Fewer mapped training tags than this give no scale (DeriveCovarianceScale fails).
inline constexpr size_t kMinCovarianceScaleTags = 20;
// DeriveCovarianceScale's segment length: about a working route on the simulated stores (their
// routes are drawn in 68-295 m), i.e. ten segments of the 1500 m training drive.
inline constexpr double kCovarianceScaleSegmentM = 150.0;

// Fails without ground truth, without tags.csv, with a drive shorter than two segments, or with
// fewer than kMinCovarianceScaleTags mapped tags; the caller then keeps the model's scale unset
// (slam::kDefaultCovarianceScale).
[[nodiscard]] StatusOr<CovarianceScaleFit> DeriveCovarianceScale(
    const io::Dataset& training, const slam::DetectionModelOptions& options = {},
    const slam::TagMapOptions& map_options = {}, double segment_m = kCovarianceScaleSegmentM);

// TrainDetectionModel, and the covariance scale of DeriveCovarianceScale set on the model; if it
// cannot be derived, `scale_status` (if given) says why and the model keeps none.
[[nodiscard]] StatusOr<slam::DetectionModel> TrainDetectionModelAndScale(
    const io::Dataset& training, const slam::DetectionModelOptions& options,
    CovarianceScaleFit* fit, Status* scale_status);

// "covariance scale 0.551 from 412 tags of 10 left-out training segments (...)", for a log line.
std::string DescribeCovarianceScaleFit(const CovarianceScaleFit& fit);

// The covariance scale `options` map with and where it comes from, for a log line, e.g. "0.42
// (derived from the training drive's tags)".
std::string DescribeCovarianceScale(const slam::TagPosteriorOptions& options,
                                    const slam::DetectionModel& model);

// One end of a loop closure the solve kept: the node of `robot` at `stamp_s`.
struct ClosureEnd {
  std::string robot;
  double stamp_s = 0.0;
};

// The trajectory's uncertainty for the tag map (slam::ChainVariances): the nodes held by kept loop
// closures, and how fast the error grows between them.
struct TrajectoryUncertainty {
  std::vector<ClosureEnd> anchors;
  slam::ChainNoise noise;
};

// The chain noise of an odometry model: the mean of its forward and lateral variance per metre
// per coordinate, its heading variance per metre, without the solver's relaxation (which widens
// odometry for the optimiser's sake, not because odometry is worse).
slam::ChainNoise ChainNoiseOf(const slam::MotionNoiseModel& motion);

// The kept closures' ends (both) from loop_closures.csv (FormatLoopClosuresCsv's columns; rows
// whose status is not "kept" are skipped).
[[nodiscard]] StatusOr<std::vector<ClosureEnd>> ReadKeptClosureEnds(
    const std::filesystem::path& path);

// Tag positions along `trajectories` (per robot, map frame; nodes at the inquiry stamps, poses
// interpolated). Rows sorted by EPC. `progress` as slam::TagMap::Recompute's. With
// `uncertainty`, every inquiry carries its pose variance (ChainVariances along the trajectory's
// path length) and the tags' covariances include it.
[[nodiscard]] StatusOr<std::vector<io::TagMapRow>> MapTags(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories,
    const slam::DetectionModel& model, const slam::TagMapOptions& options = {},
    const std::function<void(size_t done, size_t total)>& progress = nullptr,
    const TrajectoryUncertainty* uncertainty = nullptr);

// The tag map itself, as MapTags builds it. round_s > 0 replays the inquiries in fleet-time
// order with a Recompute every round_s of fleet time, as the running mapper does, so that change
// detection (slam::ChangeDetectionOptions) sees the inventory as it was over time and the map's
// change log is filled; 0 adds every inquiry before one Recompute.
[[nodiscard]] StatusOr<slam::TagMap> BuildTagMap(
    const io::Dataset& dataset, const std::map<std::string, slam::Trajectory>& trajectories,
    const slam::DetectionModel& model, const slam::TagMapOptions& options = {},
    const std::function<void(size_t done, size_t total)>& progress = nullptr,
    const TrajectoryUncertainty* uncertainty = nullptr, double round_s = 0.0);

// The detected changes' file next to the tag map (io/tag_change_log_csv.h).
inline constexpr char kTagChangesEstimatedFile[] = "tag_changes_estimated.csv";

// The map's change log as rows (EPCs from `tags`), in detection order.
std::vector<io::TagChangeLogRow> TagChangeRows(const slam::TagMap& map,
                                               const slam::TagDictionary& tags);
// "3 changes: 1 moved, 0 appeared, 2 missing".
std::string CountTagChanges(const std::vector<io::TagChangeLogRow>& rows);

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
  size_t unplaced = 0;  // Compared tags in state unplaced (counted in every statistic above).
  // Mean over compared tags of the 95 % radius (slam::Radius95) and its ratio to the mean error.
  double mean_radius95_m = 0.0;
  double radius_to_error = 0.0;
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
