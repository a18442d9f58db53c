#ifndef TAGFLEET_SLAM_GRAPH_PRIOR_POSE_COST_H_
#define TAGFLEET_SLAM_GRAPH_PRIOR_POSE_COST_H_

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// Residual of a pose prior in g2o's EDGE_SE2_PRIOR convention, with analytic Jacobian:
//   r = S · [ R_zᵀ (t − t_z) ; wrap(θ − θ_z) ],   Sᵀ S = Ω.
class PriorPoseCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  PriorPoseCost(const Pose2& measurement, const Eigen::Matrix3d& sqrt_information);

  static ceres::CostFunction* Create(const Pose2& measurement,
                                     const Eigen::Matrix3d& sqrt_information) {
    return new PriorPoseCost(measurement, sqrt_information);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Pose2 measurement_;
  Eigen::Matrix3d weight_;  // S · blockdiag(R_zᵀ, 1).
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_PRIOR_POSE_COST_H_
