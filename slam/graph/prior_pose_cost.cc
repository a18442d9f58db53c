#include "slam/graph/prior_pose_cost.h"

namespace tagfleet::slam {

PriorPoseCost::PriorPoseCost(const Pose2& measurement, const Eigen::Matrix3d& sqrt_information)
    : measurement_(measurement) {
  Eigen::Matrix3d rz_t = Eigen::Matrix3d::Identity();
  rz_t.topLeftCorner<2, 2>() = measurement.rotation().transpose();
  weight_ = sqrt_information * rz_t;
}

bool PriorPoseCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Vector3d e(x[0] - measurement_.x_m, x[1] - measurement_.y_m,
                          WrapAngle(x[2] - measurement_.theta_rad));
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = weight_ * e;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(jacobians[0]);
    j = weight_;
  }
  return true;
}

}  // namespace tagfleet::slam
