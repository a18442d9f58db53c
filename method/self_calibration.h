#ifndef TAGFLEET_METHOD_SELF_CALIBRATION_H_
#define TAGFLEET_METHOD_SELF_CALIBRATION_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/calibration_file.h"
#include "io/dataset.h"
#include "method/calibration_training.h"
#include "method/method_config.h"

namespace tagfleet::method {

// Calibration without ground truth (docs/method.md, "Calibration without ground truth"): the
// pairs of Sect. IV-D are labelled by an estimate of the training drive instead of its true
// poses, and estimate and calibration are refined in turn until the calibration stops changing.
struct SelfCalibrateOptions {
  CalibrateOptions calibrate;
  // Re-estimation rounds after round 0 (the odometry-labelled fit) before giving up.
  int max_rounds = 8;
  // Converged when no usable bin's σ (distance or angle, plain or mirrored, any model) changed
  // by this fraction or more from the previous round.
  double tolerance = 0.05;
  // Label each pair by a solve without the closures of its query's block of path, so that no
  // pair is labelled by an estimate its own closure pulled (the guard against the self-consistent
  // shrinking of σ). false labels by the method's full solve; kept to measure that failure mode.
  // A pair's query is the trainer's (the robot trained later); for a cross-robot pair it may be
  // the older fingerprint, whose closure then stays in the pair's labelling solve.
  bool holdout = true;
  // Blocks of this much path per robot alternate between the two hold-out folds. Much longer
  // than ϑ_D (combined fingerprints of different blocks share no inquiry, so their errors are
  // independent) and short enough that a pass has closures in both folds.
  double holdout_block_m = 10.0;
  // The robots' odometry noise when it is known from elsewhere (a ground-truth calibration of
  // the same robots at another site: it belongs to the robot, not to the site). Unset:
  // MotionNoiseModel's defaults. Used in every round's estimate and stored in the file.
  std::optional<slam::MotionNoiseModel> motion_noise;

  [[nodiscard]] Status Validate() const;
};

// One round, as reported on progress and kept in the result.
struct SelfCalibrationRound {
  int round = 0;  // 0: odometry-labelled.
  // Largest relative σ change from the previous round (round 0: none), and where it was.
  std::optional<double> change;
  std::string change_at;
  // Of the estimate the round's labels came from (round 0: none, each robot in its own frame).
  size_t closures = 0;
  size_t dropped = 0;  // By the closure guard.
  size_t frames = 0;   // Robots in separate frames.
  int64_t pairs = 0;   // Pairs labelled, first model.
  // σ_distance per bin of the first model (nan: unusable), for the progress line.
  std::vector<double> sigma_m;
  // Diagnostic only, never used: the estimate's joint mean error when the dataset has ground
  // truth (the self-calibration forced on a surveyed drive).
  std::optional<double> truth_error_m;
  double seconds = 0.0;
};
using SelfCalibrationProgress = std::function<void(const SelfCalibrationRound&)>;

struct SelfCalibrationResult {
  io::CalibrationSet calibration;  // The last round's; self_calibration is set.
  std::vector<SelfCalibrationRound> rounds;
  bool converged = false;
};

// The largest relative change of σ between two calibrations of the same specs, over bins usable
// in both (distance and angle, plain and mirrored bins); `where` names it. A bin usable in one
// and not the other counts as a change of 1 (100 %).
double LargestSigmaChange(const io::CalibrationSet& before, const io::CalibrationSet& after,
                          std::string* where = nullptr);

// Self-calibration of `specs` on `training`, whose ground truth, if any, is never used for
// labels. Round 0 labels same-robot pairs by odometry; each later round runs the method
// (RecommendedConfig on the previous round's calibration; its measure and ϑ_D replaced by the
// first spec's if that model is not calibrated) and labels pairs by the optimised trajectory,
// cross-robot pairs only between robots it put in one frame. The odometry noise is not fitted
// (options.motion_noise, else MotionNoiseModel's defaults): odometry cannot reveal its own error,
// and the estimate's increments are drawn towards odometry by that very noise model.
//
// Returns the result whether or not it converged (converged tells); errors are the data's or
// the options'.
[[nodiscard]] StatusOr<SelfCalibrationResult> SelfCalibrateDataset(
    const io::Dataset& training, const std::vector<ModelSpec>& specs,
    const SelfCalibrateOptions& options, const SelfCalibrationProgress& progress = {});

// The message for a run that did not converge: rounds, the last change and the tolerance.
std::string NotConvergedMessage(const SelfCalibrationResult& result,
                                const SelfCalibrateOptions& options);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SELF_CALIBRATION_H_
