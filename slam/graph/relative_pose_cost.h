#ifndef TAGFLEET_SLAM_GRAPH_RELATIVE_POSE_COST_H_
#define TAGFLEET_SLAM_GRAPH_RELATIVE_POSE_COST_H_

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// Residual of a relative-pose edge in g2o's convention (edge_error.h), with analytic Jacobians:
//   r = S · [ R_zᵀ (Rᵢᵀ (tⱼ − tᵢ) − t_z) ; wrap(θⱼ − θᵢ − θ_z) ],   Sᵀ S = Ω,
// so ‖r‖² = eᵀ Ω e is the edge's χ². Each pose is one plain 3-vector (x, y, θ): the wrap makes
// the residual independent of θ's branch, so no manifold is needed and each pose stays a single
// parameter block (fewer, larger blocks make Ceres' sparse normal equations cheaper).
class RelativePoseCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  // `sqrt_information` is S from SqrtInformation().
  RelativePoseCost(const Pose2& measurement, const Eigen::Matrix3d& sqrt_information);

  static ceres::CostFunction* Create(const Pose2& measurement,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new RelativePoseCost(measurement, sqrt_information);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double tz_x_, tz_y_, theta_z_;
  // S · blockdiag(R_zᵀ, 1): the measurement's rotation folded into the weight once.
  Eigen::Matrix3d weight_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_RELATIVE_POSE_COST_H_
