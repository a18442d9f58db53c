#include "slam/graph/relative_pose_cost.h"

#include <cmath>

namespace tagfleet::slam {

RelativePoseCost::RelativePoseCost(const Pose2& measurement,
                                   const Eigen::Matrix3d& sqrt_information)
    : tz_x_(measurement.x_m), tz_y_(measurement.y_m), theta_z_(measurement.theta_rad) {
  Eigen::Matrix3d rz_t = Eigen::Matrix3d::Identity();
  rz_t.topLeftCorner<2, 2>() = measurement.rotation().transpose();
  weight_ = sqrt_information * rz_t;
}

bool RelativePoseCost::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const double* xi = parameters[0];
  const double* xj = parameters[1];
  const double c = std::cos(xi[2]), s = std::sin(xi[2]);
  const double dx = xj[0] - xi[0], dy = xj[1] - xi[1];
  // Rᵢᵀ (tⱼ − tᵢ): pose j's position in pose i's frame.
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const Eigen::Vector3d e(lx - tz_x_, ly - tz_y_, WrapAngle(xj[2] - xi[2] - theta_z_));
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = weight_ * e;
  if (jacobians == nullptr) return true;
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  if (jacobians[0] != nullptr) {
    RowMajor3 de_dxi;
    de_dxi << -c, -s, ly,  //
        s, -c, -lx,        //
        0.0, 0.0, -1.0;
    Eigen::Map<RowMajor3> j(jacobians[0]);
    j.noalias() = weight_ * de_dxi;
  }
  if (jacobians[1] != nullptr) {
    RowMajor3 de_dxj;
    de_dxj << c, s, 0.0,  //
        -s, c, 0.0,       //
        0.0, 0.0, 1.0;
    Eigen::Map<RowMajor3> j(jacobians[1]);
    j.noalias() = weight_ * de_dxj;
  }
  return true;
}

}  // namespace tagfleet::slam
