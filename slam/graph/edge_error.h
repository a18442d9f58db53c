#ifndef TAGFLEET_SLAM_GRAPH_EDGE_ERROR_H_
#define TAGFLEET_SLAM_GRAPH_EDGE_ERROR_H_

#include <Eigen/Core>
#include <optional>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// g2o's error of a relative-pose edge with measurement Z (pose j seen from pose i):
//   e = t2v(Z⁻¹ · (Xᵢ⁻¹ · Xⱼ))
//     = [ R_zᵀ (Rᵢᵀ (tⱼ − tᵢ) − t_z) ;  wrap(θⱼ − θᵢ − θ_z) ].
// Ceres' pose_graph_2d example omits the leading R_zᵀ; with a non-isotropic information matrix
// that changes χ², so the rotation is kept here.
Eigen::Vector3d RelativePoseError(const Pose2& xi, const Pose2& xj, const Pose2& z);

// g2o's EDGE_SE2_PRIOR error, e = t2v(Z⁻¹ · X) = [ R_zᵀ (t − t_z) ; wrap(θ − θ_z) ].
Eigen::Vector3d PriorPoseError(const Pose2& x, const Pose2& z);

// χ² = eᵀ Ω e.
inline double Chi2(const Eigen::Vector3d& error, const Eigen::Matrix3d& information) {
  return error.dot(information * error);
}

// The upper-triangular S = Lᵀ of the Cholesky factorisation Ω = L Lᵀ, so that ‖S e‖² = eᵀ Ω e
// exactly (Ceres' example uses L, which gives eᵀ Lᵀ L e instead). nullopt unless Ω is symmetric
// positive definite with finite entries.
std::optional<Eigen::Matrix3d> SqrtInformation(const Eigen::Matrix3d& information);

bool IsSymmetricPositiveDefinite(const Eigen::Matrix3d& information);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_EDGE_ERROR_H_
