#ifndef TAGFLEET_SIM_ODOMETRY_NOISE_H_
#define TAGFLEET_SIM_ODOMETRY_NOISE_H_

#include <vector>

#include "sim/random_streams.h"
#include "slam/core/pose2.h"

namespace tagfleet::sim {

// Differential-drive wheel odometry errors (docs/simulator.md gives the sources).
struct OdometryNoiseParams {
  // Nominal wheelbase the odometry software uses.
  double wheelbase_m = 0.45;
  // Systematic errors, drawn once per robot: relative error of each wheel's effective radius
  // (tyre wear, load, manufacturing) and of the effective wheelbase (contact patch width).
  double wheel_radius_error_stddev = 0.0;
  double wheelbase_error_stddev = 0.0;
  // Random wheel slip: each wheel's travel error is normal with variance k^2 |distance|, k in
  // m^(1/2), independent between wheels and steps (so independent of the sampling rate).
  double wheel_slip_stddev_sqrt_m = 0.0;

  static OdometryNoiseParams NoiseFree() { return OdometryNoiseParams(); }
};

// The calibration errors of one robot.
struct OdometryBias {
  double left_radius_rel = 0.0;  // true radius = nominal * (1 + left_radius_rel)
  double right_radius_rel = 0.0;
  double wheelbase_rel = 0.0;  // true wheelbase = nominal * (1 + wheelbase_rel)
};

OdometryBias DrawOdometryBias(const OdometryNoiseParams& params, Rng& rng);

// Odometry poses at the ground-truth samples, in the robot's odom frame (identity at the first
// sample). Each step's true motion is turned into true wheel travel, the encoders count it with
// the true radii while the software converts with the nominal ones, slip noise is added, and the
// increment is rebuilt with the nominal wheelbase. Without noise and bias the result equals
// ground_truth[0]^-1 * ground_truth[k] up to rounding.
std::vector<slam::Pose2> IntegrateOdometry(const std::vector<slam::Pose2>& ground_truth,
                                           const OdometryNoiseParams& params,
                                           const OdometryBias& bias, Rng& rng);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_ODOMETRY_NOISE_H_
