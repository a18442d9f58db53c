#ifndef TAGFLEET_METHOD_CHANGE_EVALUATION_H_
#define TAGFLEET_METHOD_CHANGE_EVALUATION_H_

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "io/tag_change_log_csv.h"
#include "slam/core/pose2.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_passes.h"

// The tag map's detected changes against the dataset's true ones (tag_changes.csv): hits, delay
// and false alarms (docs/tag-mapping.md, "Inventory changes").
namespace tagfleet::method {

struct ChangeKindScore {
  size_t truth = 0;  // True changes of the kind within the data.
  size_t hit = 0;    // Reported with that kind before the tag's next true change.
  size_t close = 0;  // Of the hits with a new place: within ChangeScoring::close_m of it.
  double median_delay_s = 0.0, p90_delay_s = 0.0;  // Detected minus true time, over hits.
};

struct ChangeScoring {
  double close_m = 0.6;
  // A moved tag's deadline: the end of its new place's second qualifying pass after the move
  // (SplitIntoPasses along the ground truth, detect probability >= pass_probability).
  double pass_probability = 0.9;
  slam::TagPassOptions passes;
};

struct ChangeEvaluation {
  double hours = 0.0;  // Fleet time the inquiries span.
  ChangeKindScore moved, missing, appeared;
  // Moves whose new place was passed twice (qualifying passes) before the data end, and of those
  // the ones reported as moved within close_m by the end of the second pass.
  size_t moved_passed_twice = 0;
  size_t moved_within_two_passes = 0;
  // Tags that the map estimated and that do not change within the data, and of those the ones it
  // called moved or missing at some time.
  size_t unchanged_tags = 0;
  size_t unchanged_flagged = 0;
  size_t detected = 0;  // Every detected change.
};

// `estimated`: the EPCs the map has an estimate for. Positions of `detected` are moved by
// `map_to_truth` first.
ChangeEvaluation EvaluateChanges(const io::Dataset& dataset,
                                 const std::vector<io::TagChangeLogRow>& detected,
                                 const std::vector<slam::Epc>& estimated,
                                 const slam::DetectionModel& model,
                                 const slam::Pose2& map_to_truth = slam::Pose2(),
                                 const ChangeScoring& scoring = {});

// The same numbers as one JSON object (map-tags --json, key "changes").
nlohmann::json ChangeEvaluationJson(const ChangeEvaluation& e);
// A few lines for the terminal.
std::string FormatChangeEvaluation(const ChangeEvaluation& e);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_CHANGE_EVALUATION_H_
