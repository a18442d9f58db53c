#ifndef TAGFLEET_SLAM_LOOP_CLOSURE_MOTION_MODEL_H_
#define TAGFLEET_SLAM_LOOP_CLOSURE_MOTION_MODEL_H_

#include <Eigen/Core>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// Uncertainty of an odometry increment between two consecutive graph nodes. Wheel-odometry error
// behaves like a random walk along the path, so variances grow linearly with distance travelled
// and with the angle turned; the floors keep short increments from becoming rigid.
struct MotionNoiseModel {
  double forward_var_per_m = 0.0025;    // m^2 per m travelled (sigma 5 cm after 1 m).
  double lateral_var_per_m = 0.0009;    // m^2 per m (sigma 3 cm after 1 m).
  double heading_var_per_rad = 0.0025;  // rad^2 per rad turned.
  double heading_var_per_m = 0.0004;    // rad^2 per m travelled (wheelbase and slip).
  double min_sigma_m = 0.005;
  double min_sigma_rad = 0.002;
  // The paper relaxes motion constraints "by increasing their covariances" (Sect. V-B) so that the
  // zero-displacement loop closures can bend the trajectory: every covariance is multiplied by it.
  double relaxation = 4.0;
};

// Covariance of `increment` (the later node in the earlier node's frame), in the earlier node's
// frame, in the (x, y, theta) order of the pose-graph error.
Eigen::Matrix3d OdometryCovariance(const Pose2& increment, const MotionNoiseModel& model);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_LOOP_CLOSURE_MOTION_MODEL_H_
