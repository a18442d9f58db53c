#ifndef TAGFLEET_SLAM_PIPELINE_CALIBRATION_TRAINER_H_
#define TAGFLEET_SLAM_PIPELINE_CALIBRATION_TRAINER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/loop_closure/motion_model.h"
#include "slam/loop_closure/similarity_calibration.h"
#include "slam/similarity/antenna_mirror.h"
#include "slam/similarity/combined_fingerprint_builder.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::slam {

// One robot's training run: its inquiries in stamp order with the odometry pose (own frame) and
// the true pose (map frame) at each inquiry stamp.
struct TrainingRun {
  std::string robot;
  std::vector<Inquiry> inquiries;
  std::vector<Pose2> odometry;
  std::vector<Pose2> truth;
  // Empty: every fingerprint is scored as a query. Otherwise one flag per inquiry: whether the
  // fingerprint it completes is scored against the older ones (it is a candidate either way), so
  // that runs labelled by different estimates can split the pairs between them.
  std::vector<bool> query;
};

struct TrainingOptions {
  SimilarityMeasure measure = SimilarityMeasure::kSeq;
  CombinedFingerprintOptions combine;
  // Same-robot pairs closer than this along the path are skipped, as at run time.
  double exclusion_m = 10.0;
  double bin_width = 0.1;
  // With a mirror every pair is also scored with the query's antennas mirrored and is binned
  // under the hypothesis (as-is or mirrored) that scored higher, as run time picks it.
  AntennaMirror mirror;
};

struct TrainingResult {
  CalibrationAccumulator accumulator{0.1};
  // Pairs whose mirrored score won, headings relative to pi (RelativeToMirrored); empty without
  // a mirror.
  CalibrationAccumulator mirrored_accumulator{0.1};
  int64_t num_mirrored_pairs = 0;
  int64_t num_fingerprints = 0;
  // Pairs scored: every (newer, older) pair of combined fingerprints that shares a tag and is not
  // excluded. Pairs sharing no tag score 0 under every measure; they are left out, so bin 0 holds
  // only overlapping pairs below 0.1 (no threshold used in practice lies there).
  int64_t num_pairs = 0;
};

// Sect. IV-D: for each pair of training fingerprints, the similarity (newer as query, older as
// candidate, as at run time) and the true displacement t2v(x_older^-1 * x_newer), binned.
[[nodiscard]] StatusOr<TrainingResult> AccumulateCalibrationPairs(
    const std::vector<TrainingRun>& runs, size_t num_antennas, const TrainingOptions& options);

// Odometry noise from the same runs: per consecutive pair of inquiries, the error of the odometry
// increment against the true one, expressed in the earlier pose's frame, turned into variance
// rates per metre travelled and per radian turned (moment estimates, the MotionNoiseModel's form).
MotionNoiseModel EstimateMotionNoise(const std::vector<TrainingRun>& runs,
                                     const MotionNoiseModel& defaults);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_CALIBRATION_TRAINER_H_
