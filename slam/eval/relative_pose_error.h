#ifndef TAGFLEET_SLAM_EVAL_RELATIVE_POSE_ERROR_H_
#define TAGFLEET_SLAM_EVAL_RELATIVE_POSE_ERROR_H_

#include <cstddef>
#include <span>

#include "slam/core/odometry.h"

namespace tagfleet::slam {

// Relative pose error (Sturm et al., IROS 2012; Geiger et al., CVPR 2012, per distance): for
// each node i, the first later node j whose ground-truth path from i is at least `delta_m` long
// gives E = (G_i⁻¹ G_j)⁻¹ (X_i⁻¹ X_j). It measures drift over delta_m of travel and, unlike the
// absolute error after one rigid alignment, does not depend on where along the run an error
// happened, so it compares local accuracy across runs and with other tools (evo_rpe).
struct RelativePoseErrorStats {
  double delta_m = 0.0;
  size_t num_pairs = 0;
  // |translation of E| in metres.
  double translation_mean_m = 0.0;
  double translation_rmse_m = 0.0;
  double translation_median_m = 0.0;
  double translation_max_m = 0.0;
  // |rotation of E| in radians.
  double rotation_mean_rad = 0.0;
  double rotation_rmse_rad = 0.0;
  double rotation_max_rad = 0.0;
};

// One robot: `estimate` at its stamps against `ground_truth` interpolated there (stamps outside
// the ground truth's span are skipped). All zero (num_pairs 0) if no pair is delta_m apart.
// Requires delta_m > 0.
RelativePoseErrorStats ComputeRelativePoseError(const Trajectory& estimate,
                                                const Trajectory& ground_truth, double delta_m);

// Pairs of several robots pooled (each pair within one robot).
struct RobotPair {
  const Trajectory* estimate;
  const Trajectory* ground_truth;
};
RelativePoseErrorStats ComputeRelativePoseError(std::span<const RobotPair> robots, double delta_m);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_EVAL_RELATIVE_POSE_ERROR_H_
