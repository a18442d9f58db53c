#include "slam/loop_closure/motion_model.h"

#include <cmath>

namespace tagfleet::slam {

Eigen::Matrix3d OdometryCovariance(const Pose2& increment, const MotionNoiseModel& model) {
  const double d = std::hypot(increment.x_m, increment.y_m);
  const double turn = std::abs(WrapAngle(increment.theta_rad));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = model.forward_var_per_m * d + model.min_sigma_m * model.min_sigma_m;
  cov(1, 1) = model.lateral_var_per_m * d + model.min_sigma_m * model.min_sigma_m;
  cov(2, 2) = model.heading_var_per_rad * turn + model.heading_var_per_m * d +
              model.min_sigma_rad * model.min_sigma_rad;
  return cov * model.relaxation;
}

}  // namespace tagfleet::slam
