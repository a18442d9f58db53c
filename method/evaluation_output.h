#ifndef TAGFLEET_METHOD_EVALUATION_OUTPUT_H_
#define TAGFLEET_METHOD_EVALUATION_OUTPUT_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/status.h"
#include "method/evaluation.h"
#include "method/tag_mapping.h"

namespace tagfleet::method {

inline constexpr char kEstimatedFile[] = "estimated.csv";
inline constexpr char kLoopClosuresFile[] = "loop_closures.csv";
inline constexpr char kMetricsFile[] = "metrics.json";

// Where the inputs came from, recorded in metrics.json.
struct EvaluationInputs {
  std::string dataset;
  std::string calibration;
  std::vector<std::string> antenna_names;
};

// loop_closures.csv: query_robot,query_t,match_robot,match_t,similarity,bin,true_distance_m
// (the last empty without ground truth).
std::string FormatLoopClosuresCsv(const std::vector<ClosureReport>& closures);
// metrics.json: configuration, counts, odometry and estimate residuals (null without ground
// truth), mean constraint error, timings and the solver's summary.
nlohmann::json MetricsJson(const EvaluationResult& result, const EvaluationInputs& inputs);
// The tag map's errors against tags.csv: the "tags" object of metrics.json and the document of
// `tagfleet map-tags --json`, one definition for both. `aligned`: the tags were moved by the
// trajectory's rigid alignment (false along ground truth or when there is none).
nlohmann::json TagErrorJson(const TagErrorMetrics& metrics, bool aligned);

// Writes estimated.csv (robot,t,x,y,theta, the ground-truth columns), loop_closures.csv and
// metrics.json into `out` (created if missing).
[[nodiscard]] Status WriteEvaluation(const EvaluationResult& result, const EvaluationInputs& inputs,
                                     const std::filesystem::path& out);

// A short human summary for stdout.
std::string FormatEvaluationSummary(const EvaluationResult& result);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_EVALUATION_OUTPUT_H_
