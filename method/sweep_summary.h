#ifndef TAGFLEET_METHOD_SWEEP_SUMMARY_H_
#define TAGFLEET_METHOD_SWEEP_SUMMARY_H_

#include <optional>
#include <string>
#include <vector>

#include "method/sweep.h"

namespace tagfleet::method {

// One configuration on one scenario, over its seeds (a row of summary.csv).
struct SummaryRow {
  std::string scenario;
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  double theta_d_m = 0.0;
  double theta_s = 0.0;
  bool automatic = false;  // theta_s is the automatic choice of this (measure, ϑ_D).
  double relaxation = 0.0;
  slam::RobustLoss loss;
  size_t runs = 0;
  size_t unusable = 0;  // Solves that returned no usable solution.
  double odometry_error_mean_m = 0.0;
  double estimate_error_mean_m = 0.0;
  double estimate_error_std_m = 0.0;  // Sample standard deviation over seeds (0 for one run).
  double estimate_error_max_m = 0.0;
  double constraints_mean = 0.0;
  // Over every constraint of every seed (each constraint counts once); nullopt without any.
  std::optional<double> constraint_error_mean_m;
  double detection_ms_median = 0.0;  // Median of the per-run medians.
  double detection_ms_max = 0.0;     // Worst single query of all runs.
  double query_cpu_ms_median = 0.0;  // Thread CPU per new fingerprint: median of medians.
  double query_cpu_ms_max = 0.0;
};

// Groups rows by (scenario, measure, ϑ_D, ϑ_S, relaxation, loss), in order of first appearance.
std::vector<SummaryRow> Summarize(const std::vector<SweepRow>& rows);

// The recommended configuration: lowest mean estimate error on `scenario`; configurations within
// `tie_m` of the lowest count as tied, and the one with the smallest standard deviation wins
// (then the lowest mean). nullptr if the scenario has no rows.
const SummaryRow* Recommend(const std::vector<SummaryRow>& summary, const std::string& scenario,
                            double tie_m = 0.005);

// The configuration for a user who does not know which environment they map: among the
// configurations run on every one of `scenarios`, the one whose worst scenario mean error is
// lowest (minimax); configurations within `tie_m` of it count as tied, and the one whose worst
// scenario standard deviation is smallest wins. Returns that configuration's row of each
// scenario, in the order of `scenarios`; empty if no configuration was run on all of them.
std::vector<const SummaryRow*> RecommendAcross(const std::vector<SummaryRow>& summary,
                                               const std::vector<std::string>& scenarios,
                                               double tie_m = 0.005);

// "seq, theta_D 1 m, theta_S 0.5, relaxation 4, loss none".
std::string DescribeConfiguration(const SummaryRow& row);

std::string FormatSweepCsv(const std::vector<SweepRow>& rows);
std::string FormatSummaryCsv(const std::vector<SummaryRow>& summary);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SWEEP_SUMMARY_H_
