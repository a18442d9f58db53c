#include "slam/core/odometry.h"

#include <algorithm>
#include <cassert>

namespace tagfleet::slam {

Pose2 Trajectory::At(double stamp_s) const {
  assert(!empty());
  if (stamp_s <= stamps_s.front()) return poses.front();
  if (stamp_s >= stamps_s.back()) return poses.back();
  const auto it = std::upper_bound(stamps_s.begin(), stamps_s.end(), stamp_s);
  const size_t hi = static_cast<size_t>(it - stamps_s.begin());
  const size_t lo = hi - 1;
  const double span = stamps_s[hi] - stamps_s[lo];
  const double alpha = span > 0.0 ? (stamp_s - stamps_s[lo]) / span : 0.0;
  return Interpolate(poses[lo], poses[hi], alpha);
}

bool Trajectory::Covers(double stamp_s) const {
  return !empty() && stamp_s >= stamps_s.front() && stamp_s <= stamps_s.back();
}

}  // namespace tagfleet::slam
