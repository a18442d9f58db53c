#ifndef TAGFLEET_METHOD_CALIBRATION_TRAINING_H_
#define TAGFLEET_METHOD_CALIBRATION_TRAINING_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "slam/loop_closure/similarity_calibration.h"
#include "slam/pipeline/calibration_trainer.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::method {

// One loop-closure model to calibrate: a measure at one window distance ϑ_D.
struct ModelSpec {
  slam::SimilarityMeasure measure = slam::SimilarityMeasure::kSeq;
  double theta_d_m = 1.0;
};

// The paper's grid (Sect. V-B): every measure for ϑ_D ∈ {1, 2, 3} m, measure-major.
std::vector<ModelSpec> PaperModelSpecs();

struct CalibrateOptions {
  // Same-robot pairs closer than this along the path are left out. Must equal the run-time
  // exclusion so that training pairs are drawn from the same population as run-time candidates.
  double exclusion_m = 10.0;
  // Minimum combination density (end of Sect. IV-C.3); run time uses the value stored in the file.
  double min_inquiries_per_m = 3.0;
  slam::CalibrationOptions fit;  // Bin width 0.1 (Fig. 1), sparse-bin pooling.
  int threads = 2;               // Models are independent; each runs on one thread.
  std::string training_dataset;  // Recorded in the file.
};

// Called once per finished model, from the worker that finished it, under a lock.
struct ModelDone {
  size_t index = 0;  // Into the specs.
  size_t done = 0;   // Models finished so far, this one included.
  size_t total = 0;
  double seconds = 0.0;  // This model's training time.
};
using CalibrateProgress = std::function<void(const ModelDone&)>;

// Sect. IV-D on a dataset with ground truth: for every spec, all pairs of combined fingerprints
// (newer as query, as at run time) binned by similarity, each bin's second moment of the true
// displacement fitted with sparse-bin pooling; plus the odometry noise of the same runs
// (EstimateMotionNoise; its relaxation is left at the default, a run-time option). Models come
// back in spec order.
[[nodiscard]] StatusOr<io::CalibrationSet> CalibrateDataset(const io::Dataset& training,
                                                            const std::vector<ModelSpec>& specs,
                                                            const CalibrateOptions& options,
                                                            const CalibrateProgress& progress = {});

// CalibrateDataset's fit from prepared runs, whose `truth` holds the pose each pair is labelled
// by. Pairs form only within a group (runs labelled in one frame); a robot may appear in several
// groups if their query flags split its fingerprints. The odometry noise is estimated from every
// run against its labels.
[[nodiscard]] StatusOr<io::CalibrationSet> CalibrateRuns(
    const io::Dataset& training, const std::vector<std::vector<slam::TrainingRun>>& groups,
    const std::vector<ModelSpec>& specs, const CalibrateOptions& options,
    const CalibrateProgress& progress = {});

// One line per bin of a model: range, pairs, pooled range, σ of distance and angle, and whether
// the bin stands on its own, borrowed its neighbours' pairs, or is unusable.
std::string FormatModelTable(const io::CalibrationModel& model);
// The same as JSON (`tagfleet calibrate --json`): the model's training figures and, per bin,
// lo, hi, pairs, usable, merged, heading_agrees and, where the bin has pairs behind it,
// sigma_dist_m, sigma_angle_rad and mean_dx_m (as FormatModelTable's columns).
nlohmann::json ModelJson(const io::CalibrationModel& model);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_CALIBRATION_TRAINING_H_
