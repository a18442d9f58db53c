#ifndef TAGFLEET_SLAM_CORE_ODOMETRY_H_
#define TAGFLEET_SLAM_CORE_ODOMETRY_H_

#include <string>
#include <vector>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// A pose of one robot at one time: wheel odometry in the robot's own odom frame, or ground truth
// and estimates in the map frame (same columns, see docs/dataset-format.md).
struct StampedPose {
  std::string robot;
  double stamp_s = 0.0;
  Pose2 pose;
};
using OdometrySample = StampedPose;

// Poses of one robot sorted by strictly increasing stamp.
struct Trajectory {
  std::vector<double> stamps_s;
  std::vector<Pose2> poses;

  size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
  // Pose at `stamp_s` by SE(2) interpolation between the neighbouring samples. Stamps outside
  // [front, back] are clamped to the end poses. Requires a non-empty trajectory.
  Pose2 At(double stamp_s) const;
  // True if stamp_s lies within [front, back] (inclusive).
  bool Covers(double stamp_s) const;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_ODOMETRY_H_
