#ifndef TAGFLEET_AGENTS_ROBOT_CORRECTION_H_
#define TAGFLEET_AGENTS_ROBOT_CORRECTION_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "slam/core/odometry.h"
#include "slam/core/pose2.h"
#include "transport/messages.h"

namespace tagfleet::agent {

// The agent's own odometry (odom frame), kept so that a corrected pose from the mapper can be
// compared with the odometry at the same stamp. Bounded: the oldest half goes when full.
class OdometryHistory {
 public:
  explicit OdometryHistory(size_t max_samples = 1 << 20) : max_samples_(max_samples) {}

  // Stamps must not decrease; an equal stamp replaces the previous pose.
  void Add(double stamp_s, const slam::Pose2& pose);
  // Interpolated; clamped to the ends; nullopt while empty.
  std::optional<slam::Pose2> At(double stamp_s) const;
  size_t size() const { return track_.size(); }

 private:
  size_t max_samples_;
  slam::Trajectory track_;
};

// What the mapper's optimisation says about the robot's odometry at its latest corrected pose:
// corrected (map frame) minus odometry (odom frame) at that stamp, angle wrapped. It includes
// the offset between the robot's odom frame and the map frame, and the drift since then.
struct Correction {
  uint64_t graph_version = 0;
  double stamp_s = 0.0;
  slam::Pose2 corrected;
  slam::Pose2 odometry;
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dtheta_rad = 0.0;

  double distance_m() const { return std::hypot(dx_m, dy_m); }
};

// nullopt while the history is empty.
std::optional<Correction> ComputeCorrection(const transport::TrajectoryMsg& trajectory,
                                            const OdometryHistory& history);

// "dx=+0.213 m dy=-0.102 m dθ=+1.37°" (ASCII "dth" and "deg" when ascii is set, e.g. for the
// status detail, which must stay plain text).
std::string FormatCorrection(const Correction& c, bool ascii = false);

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_CORRECTION_H_
