#include "slam/core/pose_covariance.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace tagfleet::slam {
namespace {

// Sample covariance of f(a, b) over draws of a and b from their Gaussians.
template <typename F>
Eigen::Matrix3d MonteCarloCovariance(const UncertainPose2& a, const UncertainPose2& b, F f) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d la = a.covariance.llt().matrixL(), lb = b.covariance.llt().matrixL();
  const Pose2 mean = f(a.pose, b.pose);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  const int draws = 200000;
  for (int k = 0; k < draws; ++k) {
    const Eigen::Vector3d da = la * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d db = lb * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Pose2 pa(a.pose.x_m + da.x(), a.pose.y_m + da.y(), a.pose.theta_rad + da.z());
    const Pose2 pb(b.pose.x_m + db.x(), b.pose.y_m + db.y(), b.pose.theta_rad + db.z());
    const Pose2 r = f(pa, pb);
    const Eigen::Vector3d d(r.x_m - mean.x_m, r.y_m - mean.y_m,
                            WrapAngle(r.theta_rad - mean.theta_rad));
    sum += d * d.transpose();
  }
  return sum / draws;
}

UncertainPose2 Uncertain(double x, double y, double t, double sxy, double st) {
  UncertainPose2 p;
  p.pose = Pose2(x, y, t);
  p.covariance = Eigen::Vector3d(sxy * sxy, 0.5 * sxy * sxy, st * st).asDiagonal();
  return p;
}

TEST(PoseCovarianceTest, CompositionMatchesSampling) {
  const UncertainPose2 a = Uncertain(1.0, -2.0, 0.7, 0.05, 0.02);
  const UncertainPose2 b = Uncertain(3.0, 0.5, -0.4, 0.04, 0.03);
  const UncertainPose2 c = ComposeUncertain(a, b);
  EXPECT_TRUE(ApproxEqual(c.pose, a.pose * b.pose));
  const Eigen::Matrix3d mc =
      MonteCarloCovariance(a, b, [](const Pose2& p, const Pose2& q) { return p * q; });
  EXPECT_LT((c.covariance - mc).norm(), 0.05 * mc.norm());
}

TEST(PoseCovarianceTest, InverseMatchesSamplingAndComposesToIdentity) {
  const UncertainPose2 p = Uncertain(2.0, 1.0, 1.2, 0.05, 0.03);
  const UncertainPose2 inv = InverseUncertain(p);
  EXPECT_TRUE(ApproxEqual(inv.pose * p.pose, Pose2::Identity()));
  const UncertainPose2 none;  // Exact identity: only p's uncertainty is sampled.
  const Eigen::Matrix3d mc = MonteCarloCovariance(
      p, Uncertain(0, 0, 0, 1e-9, 1e-9), [](const Pose2& q, const Pose2&) { return q.Inverse(); });
  EXPECT_LT((inv.covariance - mc).norm(), 0.05 * mc.norm());
  EXPECT_TRUE(ComposeUncertain(none, none).covariance.isZero());
}

}  // namespace
}  // namespace tagfleet::slam
