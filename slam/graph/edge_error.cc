#include "slam/graph/edge_error.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace tagfleet::slam {

Eigen::Vector3d RelativePoseError(const Pose2& xi, const Pose2& xj, const Pose2& z) {
  return z.Inverse().Compose(xi.Inverse().Compose(xj)).ToVector();
}

Eigen::Vector3d PriorPoseError(const Pose2& x, const Pose2& z) {
  return z.Inverse().Compose(x).ToVector();
}

bool IsSymmetricPositiveDefinite(const Eigen::Matrix3d& information) {
  if (!information.allFinite()) return false;
  const double scale = information.cwiseAbs().maxCoeff();
  if (!((information - information.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) {
    return false;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(information);
  if (llt.info() != Eigen::Success) return false;
  // LLT succeeds on some semidefinite matrices through rounding; require a clearly positive pivot.
  const Eigen::Vector3d pivots = Eigen::Matrix3d(llt.matrixL()).diagonal();
  return pivots.minCoeff() > 1e-12 * std::sqrt(scale);
}

std::optional<Eigen::Matrix3d> SqrtInformation(const Eigen::Matrix3d& information) {
  if (!IsSymmetricPositiveDefinite(information)) return std::nullopt;
  const Eigen::LLT<Eigen::Matrix3d> llt(information);
  return Eigen::Matrix3d(llt.matrixU());
}

}  // namespace tagfleet::slam
