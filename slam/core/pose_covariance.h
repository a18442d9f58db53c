#ifndef TAGFLEET_SLAM_CORE_POSE_COVARIANCE_H_
#define TAGFLEET_SLAM_CORE_POSE_COVARIANCE_H_

#include <Eigen/Core>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// A pose with the covariance of its (x, y, theta) in its parent frame.
struct UncertainPose2 {
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

// a * b with first-order propagation of two independent uncertainties through the composition
// (the Jacobians of t_a + R_a t_b, theta_a + theta_b with respect to a and to b).
UncertainPose2 ComposeUncertain(const UncertainPose2& a, const UncertainPose2& b);
// p^-1 with first-order propagation.
UncertainPose2 InverseUncertain(const UncertainPose2& p);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_POSE_COVARIANCE_H_
