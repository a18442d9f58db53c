#ifndef TAGFLEET_SIM_TRAJECTORY_GENERATOR_H_
#define TAGFLEET_SIM_TRAJECTORY_GENERATOR_H_

#include <vector>

#include "sim/lateral_wander.h"
#include "sim/random_streams.h"
#include "sim/route.h"
#include "slam/core/pose2.h"

namespace tagfleet::sim {

struct MotionSpec {
  // Cruise speed, redrawn uniformly every speed_change_{min,max}_m of driving.
  double min_speed_mps = 0.3;
  double max_speed_mps = 0.5;
  double speed_change_min_m = 4.0;
  double speed_change_max_m = 12.0;
  double accel_mps2 = 0.3;
  double decel_mps2 = 0.3;
  // Slows down in curves: v <= sqrt(a_lat / curvature).
  double max_lateral_accel_mps2 = 0.2;
  double rotate_speed_radps = 0.6;
  double rotate_accel_radps2 = 0.8;
  // The robot stands this long before it starts and after it arrives.
  double start_wait_s = 2.0;
  double end_wait_s = 1.0;
  double sample_period_s = 0.1;
  LateralWanderSpec wander;
};

// Ground truth of one robot in the map frame at a fixed rate, starting at stamp 0.
struct TimedTrajectory {
  std::vector<double> stamps_s;
  std::vector<slam::Pose2> poses;
  double length_m = 0.0;  // sum of distances between consecutive samples
  double duration_s = 0.0;
  double moving_time_s = 0.0;  // time with translational speed above 1 cm/s
};

// Drives the route: speed profile with acceleration limits, stops and slowing in curves, sideways
// wander, on-the-spot turns between runs. The route must have at least one run.
TimedTrajectory GenerateTrajectory(const Route& route, const MotionSpec& spec, Rng& rng);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_TRAJECTORY_GENERATOR_H_
