#include "slam/graph/relative_pose_cost.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>

#include "slam/graph/edge_error.h"
#include "slam/graph/prior_pose_cost.h"

namespace tagfleet::slam {
namespace {

Pose2 RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-20.0, 20.0), ang(-M_PI, M_PI);
  return Pose2(pos(rng), pos(rng), ang(rng));
}

Eigen::Matrix3d RandomInformation(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i) = u(rng);
  return a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity();
}

using Jacobian = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Evaluates `cost` at `blocks`, returning the residual and analytic Jacobians.
Eigen::Vector3d EvaluateAnalytic(const ceres::CostFunction& cost,
                                 std::vector<std::array<double, 3>>& blocks,
                                 std::vector<Jacobian>& jacobians) {
  std::vector<const double*> params;
  std::vector<double*> jac;
  jacobians.resize(blocks.size());
  for (size_t k = 0; k < blocks.size(); ++k) {
    params.push_back(blocks[k].data());
    jac.push_back(jacobians[k].data());
  }
  Eigen::Vector3d r;
  EXPECT_TRUE(cost.Evaluate(params.data(), r.data(), jac.data()));
  return r;
}

// Central differences, step 1e-6.
std::vector<Jacobian> NumericJacobians(const ceres::CostFunction& cost,
                                       std::vector<std::array<double, 3>> blocks) {
  std::vector<Jacobian> out(blocks.size());
  const double h = 1e-6;
  for (size_t k = 0; k < blocks.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      std::vector<std::array<double, 3>> plus = blocks, minus = blocks;
      plus[k][c] += h;
      minus[k][c] -= h;
      std::vector<const double*> pp, pm;
      for (size_t b = 0; b < blocks.size(); ++b) {
        pp.push_back(plus[b].data());
        pm.push_back(minus[b].data());
      }
      Eigen::Vector3d rp, rm;
      EXPECT_TRUE(cost.Evaluate(pp.data(), rp.data(), nullptr));
      EXPECT_TRUE(cost.Evaluate(pm.data(), rm.data(), nullptr));
      out[k].col(c) = (rp - rm) / (2 * h);
    }
  }
  return out;
}

// Keeps θⱼ − θᵢ − θ_z away from ±π, where the wrapped residual jumps and differences break.
bool NearWrap(double angle) { return std::abs(WrapAngle(angle)) > M_PI - 1e-3; }

TEST(RelativePoseCostTest, ResidualIsWeightedG2oError) {
  std::mt19937 rng(21);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng), z = RandomPose(rng);
    const Eigen::Matrix3d info = RandomInformation(rng);
    const Eigen::Matrix3d s = *SqrtInformation(info);
    const std::unique_ptr<ceres::CostFunction> cost(RelativePoseCost::Create(z, s));
    std::vector<std::array<double, 3>> blocks = {{xi.x_m, xi.y_m, xi.theta_rad},
                                                 {xj.x_m, xj.y_m, xj.theta_rad}};
    std::vector<Jacobian> jac;
    const Eigen::Vector3d r = EvaluateAnalytic(*cost, blocks, jac);
    const Eigen::Vector3d e = RelativePoseError(xi, xj, z);
    EXPECT_LT((r - s * e).norm(), 1e-8 * (1 + r.norm()));
    EXPECT_NEAR(r.squaredNorm(), Chi2(e, info), 1e-8 * (1 + r.squaredNorm()));
  }
}

TEST(RelativePoseCostTest, ResidualIgnoresHeadingBranch) {
  std::mt19937 rng(22);
  for (int i = 0; i < 200; ++i) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng), z = RandomPose(rng);
    const std::unique_ptr<ceres::CostFunction> cost(
        RelativePoseCost::Create(z, Eigen::Matrix3d::Identity()));
    std::vector<std::array<double, 3>> a = {{xi.x_m, xi.y_m, xi.theta_rad},
                                            {xj.x_m, xj.y_m, xj.theta_rad}};
    std::vector<std::array<double, 3>> b = a;
    b[0][2] += 2 * M_PI * (i % 5 - 2);
    b[1][2] -= 4 * M_PI;
    std::vector<Jacobian> ja, jb;
    EXPECT_LT((EvaluateAnalytic(*cost, a, ja) - EvaluateAnalytic(*cost, b, jb)).norm(), 1e-9);
  }
}

TEST(RelativePoseCostTest, JacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(23);
  int checked = 0;
  while (checked < 1000) {
    const Pose2 xi = RandomPose(rng), xj = RandomPose(rng), z = RandomPose(rng);
    if (NearWrap(xj.theta_rad - xi.theta_rad - z.theta_rad)) continue;
    const std::unique_ptr<ceres::CostFunction> cost(
        RelativePoseCost::Create(z, *SqrtInformation(RandomInformation(rng))));
    std::vector<std::array<double, 3>> blocks = {{xi.x_m, xi.y_m, xi.theta_rad},
                                                 {xj.x_m, xj.y_m, xj.theta_rad}};
    std::vector<Jacobian> analytic;
    EvaluateAnalytic(*cost, blocks, analytic);
    const std::vector<Jacobian> numeric = NumericJacobians(*cost, blocks);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT((analytic[k] - numeric[k]).cwiseAbs().maxCoeff(),
                1e-5 * (1 + analytic[k].cwiseAbs().maxCoeff()))
          << "block " << k << "\nanalytic\n"
          << analytic[k] << "\nnumeric\n"
          << numeric[k];
    }
    ++checked;
  }
}

TEST(PriorPoseCostTest, ResidualAndJacobianMatchG2oPriorError) {
  std::mt19937 rng(24);
  int checked = 0;
  while (checked < 1000) {
    const Pose2 x = RandomPose(rng), z = RandomPose(rng);
    if (NearWrap(x.theta_rad - z.theta_rad)) continue;
    const Eigen::Matrix3d info = RandomInformation(rng);
    const Eigen::Matrix3d s = *SqrtInformation(info);
    const std::unique_ptr<ceres::CostFunction> cost(PriorPoseCost::Create(z, s));
    std::vector<std::array<double, 3>> blocks = {{x.x_m, x.y_m, x.theta_rad}};
    std::vector<Jacobian> analytic;
    const Eigen::Vector3d r = EvaluateAnalytic(*cost, blocks, analytic);
    EXPECT_LT((r - s * PriorPoseError(x, z)).norm(), 1e-8 * (1 + r.norm()));
    const std::vector<Jacobian> numeric = NumericJacobians(*cost, blocks);
    EXPECT_LT((analytic[0] - numeric[0]).cwiseAbs().maxCoeff(),
              1e-5 * (1 + analytic[0].cwiseAbs().maxCoeff()));
    ++checked;
  }
}

}  // namespace
}  // namespace tagfleet::slam
