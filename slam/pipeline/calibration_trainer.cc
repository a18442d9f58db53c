#include "slam/pipeline/calibration_trainer.h"

#include <cmath>

#include "slam/pipeline/fingerprint_history.h"

namespace tagfleet::slam {

StatusOr<TrainingResult> AccumulateCalibrationPairs(const std::vector<TrainingRun>& runs,
                                                    size_t num_antennas,
                                                    const TrainingOptions& options) {
  TAGFLEET_ASSIGN_OR_RETURN(auto history_or,
                            FingerprintHistory::Create(options.combine, num_antennas));
  FingerprintHistory& history = history_or;
  TAGFLEET_RETURN_IF_ERROR(history.SetMirror(options.mirror));
  TrainingResult result;
  result.accumulator = CalibrationAccumulator(options.bin_width);
  result.mirrored_accumulator = CalibrationAccumulator(options.bin_width);

  // Robots are taken one after the other; cross-robot pairs still form since every earlier
  // robot's fingerprints are candidates.
  for (const TrainingRun& run : runs) {
    if (run.inquiries.size() != run.odometry.size() || run.inquiries.size() != run.truth.size() ||
        (!run.query.empty() && run.query.size() != run.inquiries.size()))
      return InvalidArgumentError("training run of " + run.robot +
                                  ": inquiries, odometry, truth and query flags differ in length");
    const uint32_t robot = history.RobotId(run.robot);
    for (size_t i = 0; i < run.inquiries.size(); ++i) {
      TAGFLEET_ASSIGN_OR_RETURN(auto key, history.Add(robot, run.inquiries[i], run.odometry[i]));
      if (!history.node(key).combined) continue;
      if (!run.query.empty() && !run.query[i]) {
        history.MakeCandidate(key);
        continue;
      }
      ++result.num_fingerprints;
      const Pose2& newer = run.truth[i];
      result.num_pairs += history.ScoreCandidates(
          key, options.measure, options.exclusion_m, [&](const NodeKey& cand, double s, double m) {
            const Pose2& older = runs[cand.robot].truth[cand.index];
            const Eigen::Vector3d delta = older.Between(newer).ToVector();
            if (m > s) {
              result.mirrored_accumulator.Add(m, RelativeToMirrored(delta));
              ++result.num_mirrored_pairs;
            } else {
              result.accumulator.Add(s, delta);
            }
          });
      history.MakeCandidate(key);
    }
  }
  return result;
}

MotionNoiseModel EstimateMotionNoise(const std::vector<TrainingRun>& runs,
                                     const MotionNoiseModel& defaults) {
  double sum_d = 0.0, sum_turn = 0.0, ex2 = 0.0, ey2 = 0.0, et2 = 0.0;
  double et2_straight = 0.0, d_straight = 0.0;
  for (const TrainingRun& run : runs) {
    for (size_t i = 1; i < run.odometry.size() && i < run.truth.size(); ++i) {
      const Pose2 odo = run.odometry[i - 1].Between(run.odometry[i]);
      const Pose2 tru = run.truth[i - 1].Between(run.truth[i]);
      const Eigen::Vector3d e = odo.Between(tru).ToVector();
      const double d = std::hypot(odo.x_m, odo.y_m);
      const double turn = std::abs(odo.ToVector().z());
      sum_d += d;
      sum_turn += turn;
      ex2 += e.x() * e.x();
      ey2 += e.y() * e.y();
      et2 += e.z() * e.z();
      if (turn < 0.05 * std::max(d, 1e-3)) {
        et2_straight += e.z() * e.z();
        d_straight += d;
      }
    }
  }
  MotionNoiseModel m = defaults;
  if (sum_d <= 0.0) return m;
  m.forward_var_per_m = ex2 / sum_d;
  m.lateral_var_per_m = ey2 / sum_d;
  // Heading error splits into a part per metre (seen on straight increments) and the rest,
  // charged per radian turned.
  m.heading_var_per_m = d_straight > 0.0 ? et2_straight / d_straight : 0.0;
  const double rest = std::max(0.0, et2 - m.heading_var_per_m * sum_d);
  m.heading_var_per_rad = sum_turn > 0.0 ? rest / sum_turn : defaults.heading_var_per_rad;
  return m;
}

}  // namespace tagfleet::slam
