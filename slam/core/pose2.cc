#include "slam/core/pose2.h"

#include <Eigen/Geometry>

namespace tagfleet::slam {

double WrapAngle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double a = std::remainder(angle_rad, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Eigen::Matrix2d Pose2::rotation() const {
  return Eigen::Rotation2Dd(theta_rad).toRotationMatrix();
}

Pose2 Pose2::Compose(const Pose2& other) const {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return Pose2(x_m + c * other.x_m - s * other.y_m, y_m + s * other.x_m + c * other.y_m,
               WrapAngle(theta_rad + other.theta_rad));
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return Pose2(-c * x_m - s * y_m, s * x_m - c * y_m, WrapAngle(-theta_rad));
}

Eigen::Vector2d Pose2::TransformPoint(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return {x_m + c * p.x() - s * p.y(), y_m + s * p.x() + c * p.y()};
}

Pose2 Interpolate(const Pose2& a, const Pose2& b, double alpha) {
  const double dtheta = WrapAngle(b.theta_rad - a.theta_rad);
  return Pose2(a.x_m + alpha * (b.x_m - a.x_m), a.y_m + alpha * (b.y_m - a.y_m),
               WrapAngle(a.theta_rad + alpha * dtheta));
}

bool ApproxEqual(const Pose2& a, const Pose2& b, double tol_m, double tol_rad) {
  return std::abs(a.x_m - b.x_m) <= tol_m && std::abs(a.y_m - b.y_m) <= tol_m &&
         std::abs(WrapAngle(a.theta_rad - b.theta_rad)) <= tol_rad;
}

}  // namespace tagfleet::slam
