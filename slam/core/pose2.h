#ifndef TAGFLEET_SLAM_CORE_POSE2_H_
#define TAGFLEET_SLAM_CORE_POSE2_H_

#include <Eigen/Core>
#include <cmath>

namespace tagfleet::slam {

// Wraps an angle to (-pi, pi], g2o's convention for the rotation part of an error.
double WrapAngle(double angle_rad);

// A rigid transform in the plane: rotation by theta_rad, then translation (x_m, y_m).
// As a robot pose it maps robot-frame points into the parent (odom or map) frame.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;

  Pose2() = default;
  Pose2(double x, double y, double theta) : x_m(x), y_m(y), theta_rad(theta) {}

  static Pose2 Identity() { return Pose2(); }
  // v2t: from the vector (x, y, theta).
  static Pose2 FromVector(const Eigen::Vector3d& v) { return Pose2(v.x(), v.y(), v.z()); }
  // t2v: (x, y, theta) with theta wrapped.
  Eigen::Vector3d ToVector() const { return {x_m, y_m, WrapAngle(theta_rad)}; }

  Eigen::Vector2d translation() const { return {x_m, y_m}; }
  Eigen::Matrix2d rotation() const;

  // this * other: other expressed in this pose's parent frame.
  Pose2 Compose(const Pose2& other) const;
  Pose2 Inverse() const;
  // this^-1 * other: other expressed in this pose's frame.
  Pose2 Between(const Pose2& other) const { return Inverse().Compose(other); }
  Eigen::Vector2d TransformPoint(const Eigen::Vector2d& p) const;

  Pose2 operator*(const Pose2& other) const { return Compose(other); }
};

// Interpolates on SE(2) along the straight line in (x, y) and the shortest arc in theta.
// alpha = 0 gives a, alpha = 1 gives b; values outside [0, 1] extrapolate.
Pose2 Interpolate(const Pose2& a, const Pose2& b, double alpha);

// Component-wise equality with the angle difference wrapped.
bool ApproxEqual(const Pose2& a, const Pose2& b, double tol_m = 1e-9, double tol_rad = 1e-9);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_POSE2_H_
