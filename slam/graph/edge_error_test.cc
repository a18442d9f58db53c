#include "slam/graph/edge_error.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace tagfleet::slam {
namespace {

Pose2 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI);
  return Pose2(pos(rng), pos(rng), ang(rng));
}

// A random symmetric positive definite matrix with sizeable off-diagonal terms.
Eigen::Matrix3d RandomInformation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i) = u(rng);
  return a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity();
}

TEST(RelativePoseErrorTest, MatchesG2oFormulaWrittenOut) {
  std::mt19937 rng(11);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng), z = RandomPose(rng);
    const Eigen::Vector3d e = RelativePoseError(xi, xj, z);
    const Eigen::Vector2d exy =
        z.rotation().transpose() *
        (xi.rotation().transpose() * (xj.translation() - xi.translation()) - z.translation());
    EXPECT_NEAR(e.x(), exy.x(), 1e-9);
    EXPECT_NEAR(e.y(), exy.y(), 1e-9);
    EXPECT_NEAR(WrapAngle(e.z() - (xj.theta_rad - xi.theta_rad - z.theta_rad)), 0.0, 1e-12);
    EXPECT_GT(e.z(), -M_PI);
    EXPECT_LE(e.z(), M_PI);
  }
}

TEST(RelativePoseErrorTest, ZeroWhenMeasurementHoldsExactly) {
  std::mt19937 rng(12);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 xi = RandomPose(rng), z = RandomPose(rng);
    EXPECT_LT(RelativePoseError(xi, xi * z, z).norm(), 1e-9);
    EXPECT_LT(PriorPoseError(z, z).norm(), 1e-12);
  }
}

TEST(PriorPoseErrorTest, IsRelativeErrorFromIdentity) {
  std::mt19937 rng(13);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 x = RandomPose(rng), z = RandomPose(rng);
    EXPECT_LT((PriorPoseError(x, z) - RelativePoseError(Pose2(), x, z)).norm(), 1e-9);
  }
}

TEST(SqrtInformationTest, SquaredNormOfWeightedErrorIsChi2) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int differs_from_l = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d info = RandomInformation(rng);
    const Eigen::Vector3d e(u(rng), u(rng), u(rng));
    const auto s = SqrtInformation(info);
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->isUpperTriangular());
    const double chi2 = Chi2(e, info);
    EXPECT_NEAR((*s * e).squaredNorm(), chi2, 1e-9 * (1 + chi2));
    // The lower factor L (as in Ceres' pose_graph_2d) gives a different value in general.
    const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(info).matrixL();
    differs_from_l += std::abs((l * e).squaredNorm() - chi2) > 1e-6 * (1 + chi2);
  }
  EXPECT_GT(differs_from_l, 900);
}

TEST(SqrtInformationTest, RejectsMatricesThatAreNotPositiveDefinite) {
  EXPECT_FALSE(SqrtInformation(Eigen::Matrix3d::Zero()));
  EXPECT_FALSE(SqrtInformation(Eigen::Vector3d(1, 1, 0).asDiagonal().toDenseMatrix()));
  EXPECT_FALSE(SqrtInformation(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix()));
  Eigen::Matrix3d asym = Eigen::Matrix3d::Identity();
  asym(0, 1) = 0.5;
  EXPECT_FALSE(SqrtInformation(asym));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::nan("");
  EXPECT_FALSE(SqrtInformation(nan));
  // Rank 2 although every diagonal entry is positive.
  Eigen::Vector3d v(1, 2, 3);
  Eigen::Matrix3d rank2 =
      v * v.transpose() + Eigen::Vector3d(0, 3, -2) * Eigen::Vector3d(0, 3, -2).transpose();
  EXPECT_FALSE(SqrtInformation(rank2));
  EXPECT_TRUE(SqrtInformation(Eigen::Matrix3d::Identity()));
}

}  // namespace
}  // namespace tagfleet::slam
