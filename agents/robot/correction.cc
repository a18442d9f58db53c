#include "agents/robot/correction.h"

#include <fmt/format.h>

#include <numbers>

namespace tagfleet::agent {

void OdometryHistory::Add(double stamp_s, const slam::Pose2& pose) {
  if (!track_.empty() && stamp_s <= track_.stamps_s.back()) {
    if (stamp_s == track_.stamps_s.back()) track_.poses.back() = pose;
    return;  // Out of order: the source guarantees order, so ignore rather than corrupt.
  }
  if (track_.size() >= max_samples_) {
    const size_t keep = max_samples_ / 2;
    track_.stamps_s.erase(track_.stamps_s.begin(),
                          track_.stamps_s.end() - static_cast<std::ptrdiff_t>(keep));
    track_.poses.erase(track_.poses.begin(), track_.poses.end() - static_cast<std::ptrdiff_t>(keep));
  }
  track_.stamps_s.push_back(stamp_s);
  track_.poses.push_back(pose);
}

std::optional<slam::Pose2> OdometryHistory::At(double stamp_s) const {
  if (track_.empty()) return std::nullopt;
  return track_.At(stamp_s);
}

std::optional<Correction> ComputeCorrection(const transport::TrajectoryMsg& trajectory,
                                            const OdometryHistory& history) {
  const std::optional<slam::Pose2> odometry = history.At(trajectory.latest_stamp_s);
  if (!odometry.has_value()) return std::nullopt;
  Correction c;
  c.graph_version = trajectory.graph_version;
  c.stamp_s = trajectory.latest_stamp_s;
  c.corrected = trajectory.latest_pose;
  c.odometry = *odometry;
  c.dx_m = c.corrected.x_m - c.odometry.x_m;
  c.dy_m = c.corrected.y_m - c.odometry.y_m;
  c.dtheta_rad = slam::WrapAngle(c.corrected.theta_rad - c.odometry.theta_rad);
  return c;
}

std::string FormatCorrection(const Correction& c, bool ascii) {
  const double deg = c.dtheta_rad * 180.0 / std::numbers::pi;
  return fmt::format("dx={:+.3f} m dy={:+.3f} m {}={:+.2f}{}", c.dx_m, c.dy_m,
                     ascii ? "dth" : "dθ", deg, ascii ? " deg" : "°");
}

}  // namespace tagfleet::agent
