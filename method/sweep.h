#ifndef TAGFLEET_METHOD_SWEEP_H_
#define TAGFLEET_METHOD_SWEEP_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "method/method_config.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::method {

// One trajectory of the experiment.
struct SweepDataset {
  std::string scenario;
  uint64_t seed = 0;
  io::Dataset dataset;
};

// The experiment of Sect. V-B: every combination of these values on every dataset.
struct SweepGrid {
  std::vector<slam::SimilarityMeasure> measures = {slam::SimilarityMeasure::kSingle,
                                                   slam::SimilarityMeasure::kSeq,
                                                   slam::SimilarityMeasure::kTerm};
  std::vector<double> theta_d_m = {1.0, 2.0, 3.0};
  std::vector<double> theta_s = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::vector<double> relaxation = {4.0};
  // Beyond the paper: robust losses on loop closures; kNone is the paper's least squares.
  std::vector<slam::RobustLoss> losses = {slam::RobustLoss{}};
  slam::InitMethod init = slam::InitMethod::kAsGiven;
  double exclusion_m = 10.0;
  int max_iterations = 100;
  // As evaluate: reject closures inconsistent with their calibrated covariance.
  ClosureSelection closure_selection = MethodConfig{}.closure_selection;
  // Also run every (measure, ϑ_D) at its automatic ϑ_S (ChooseThetaS) if the grid lacks it, and
  // flag those rows, so that the automatic choice stands beside the best fixed one.
  bool automatic_threshold = true;

  [[nodiscard]] Status Validate() const;
  // Optimisations per dataset: |measures| · |ϑ_D| · |ϑ_S| · |relaxation| · |losses|, without the
  // automatic thresholds the grid lacks.
  size_t RunsPerDataset() const;
};

// One optimised configuration on one dataset (a row of sweep.csv).
struct SweepRow {
  std::string scenario;
  uint64_t seed = 0;
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  double theta_d_m = 0.0;
  double theta_s = 0.0;
  bool automatic = false;  // theta_s is this (measure, ϑ_D)'s automatic choice.
  double relaxation = 0.0;
  slam::RobustLoss loss;
  double odometry_error_m = 0.0;  // Mean residual per node, NaN without ground truth.
  double estimate_error_m = 0.0;
  size_t constraints = 0;
  size_t constraints_with_truth = 0;
  double constraint_error_sum_m = 0.0;
  std::optional<double> constraint_error_m() const;
  // Per query of this (dataset, measure, ϑ_D); detection does not depend on ϑ_S.
  double detection_ms_median = 0.0;
  double detection_ms_p99 = 0.0;
  double detection_ms_max = 0.0;
  // Thread CPU time per new fingerprint, detection included (FeedCpuTimes).
  double query_cpu_ms_median = 0.0;
  double query_cpu_ms_max = 0.0;
  double optimization_s = 0.0;
  int iterations = 0;
  bool usable = true;  // The solver's solution was usable; otherwise the error is odometry's.
};

// (runs done, runs total); called under a lock, from worker threads.
using SweepProgress = std::function<void(size_t, size_t)>;

// Detection runs once per (dataset, measure, ϑ_D) at the lowest ϑ_S; every ϑ_S, relaxation and
// loss is then derived from it exactly (GraphAtThreshold) and optimised. Jobs run on `threads`
// threads; rows come back in a fixed order (dataset, measure, ϑ_D, ϑ_S, relaxation, loss) that
// does not depend on the thread count.
[[nodiscard]] StatusOr<std::vector<SweepRow>> RunSweep(const std::vector<SweepDataset>& datasets,
                                                       const io::CalibrationSet& calibration,
                                                       const SweepGrid& grid, int threads,
                                                       const SweepProgress& progress = {});

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SWEEP_H_
