#include "slam/core/pose_covariance.h"

#include <cmath>

namespace tagfleet::slam {

UncertainPose2 ComposeUncertain(const UncertainPose2& a, const UncertainPose2& b) {
  const double c = std::cos(a.pose.theta_rad), s = std::sin(a.pose.theta_rad);
  const double bx = b.pose.x_m, by = b.pose.y_m;
  Eigen::Matrix3d ja = Eigen::Matrix3d::Identity();
  ja(0, 2) = -s * bx - c * by;
  ja(1, 2) = c * bx - s * by;
  Eigen::Matrix3d jb = Eigen::Matrix3d::Identity();
  jb(0, 0) = c;
  jb(0, 1) = -s;
  jb(1, 0) = s;
  jb(1, 1) = c;
  UncertainPose2 out;
  out.pose = a.pose * b.pose;
  out.covariance = ja * a.covariance * ja.transpose() + jb * b.covariance * jb.transpose();
  return out;
}

UncertainPose2 InverseUncertain(const UncertainPose2& p) {
  const double c = std::cos(p.pose.theta_rad), s = std::sin(p.pose.theta_rad);
  const double x = p.pose.x_m, y = p.pose.y_m;
  // p^-1 = (-c x - s y, s x - c y, -theta).
  Eigen::Matrix3d j;
  j << -c, -s, s * x - c * y,  //
      s, -c, c * x + s * y,    //
      0, 0, -1;
  UncertainPose2 out;
  out.pose = p.pose.Inverse();
  out.covariance = j * p.covariance * j.transpose();
  return out;
}

}  // namespace tagfleet::slam
