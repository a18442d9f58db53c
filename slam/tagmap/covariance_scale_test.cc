#include "slam/tagmap/covariance_scale.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>
#include <vector>

namespace tagfleet::slam {
namespace {

// `n` errors drawn from N(0, true_scale * scaled + fixed) for a few differently shaped `scaled`
// covariances, as a mapped tag's error would be if the posterior's spread were off by
// 1 / true_scale.
std::vector<CovarianceScaleSample> GaussianSamples(int n, double true_scale,
                                                   const Eigen::Matrix2d& fixed, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> sd(0.1, 1.5), angle(0.0, 3.14159);
  std::vector<CovarianceScaleSample> out;
  for (int i = 0; i < n; ++i) {
    const double a = angle(rng);
    Eigen::Matrix2d rot;
    rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    const Eigen::Vector2d sigma(sd(rng), sd(rng));
    CovarianceScaleSample s;
    s.scaled = rot * sigma.cwiseAbs2().asDiagonal() * rot.transpose();
    s.fixed = fixed;
    const Eigen::Matrix2d truth = true_scale * s.scaled + fixed;
    s.error = truth.llt().matrixL() * Eigen::Vector2d(normal(rng), normal(rng));
    out.push_back(s);
  }
  return out;
}

TEST(CovarianceScaleTest, ChiSquareQuantileOfTwoDegrees) {
  EXPECT_NEAR(ChiSquare2Quantile(0.95), 5.991, 1e-3);
  EXPECT_NEAR(ChiSquare2Quantile(0.5), 1.386, 1e-3);
}

TEST(CovarianceScaleTest, RecoversTheScaleOfGaussianErrors) {
  for (double true_scale : {0.3, 1.0, 2.5}) {
    const auto samples = GaussianSamples(20000, true_scale, Eigen::Matrix2d::Zero(), 7);
    const double s = FitCovarianceScale(samples);
    EXPECT_NEAR(s / true_scale, 1.0, 0.05) << true_scale;
    // By construction 95 % of the samples lie inside their scaled 95 % ellipse.
    int inside = 0;
    for (const auto& x : samples)
      inside += x.error.dot((s * x.scaled).inverse() * x.error) <= ChiSquare2Quantile(0.95);
    EXPECT_NEAR(inside / 20000.0, 0.95, 1e-3);
  }
}

TEST(CovarianceScaleTest, AnUnscaledPartIsLeftOutOfTheScale) {
  const Eigen::Matrix2d fixed = 0.2 * Eigen::Matrix2d::Identity();
  const auto samples = GaussianSamples(20000, 0.5, fixed, 11);
  EXPECT_NEAR(FitCovarianceScale(samples) / 0.5, 1.0, 0.06);
  // The closed form on the whole covariance would not recover it: the fixed part is not scaled.
  auto whole = samples;
  for (auto& x : whole) {
    x.scaled += x.fixed;
    x.fixed.setZero();
  }
  EXPECT_GT(std::abs(FitCovarianceScale(whole) / 0.5 - 1.0), 0.1);
}

TEST(CovarianceScaleTest, EdgeCases) {
  EXPECT_EQ(FitCovarianceScale({}), 0.0);
  // Samples that only have a fixed part, all inside: the scale cannot matter, the smallest wins.
  CovarianceScaleSample tight;
  tight.fixed = Eigen::Matrix2d::Identity();
  tight.error = Eigen::Vector2d(0.1, 0.0);
  std::vector<CovarianceScaleSample> fixed_only(10, tight);
  EXPECT_EQ(FitCovarianceScale(fixed_only), kMinCovarianceScale);
  // ... all outside: no scale helps, the largest is returned.
  for (auto& x : fixed_only) x.error = Eigen::Vector2d(10.0, 0.0);
  EXPECT_EQ(FitCovarianceScale(fixed_only), kMaxCovarianceScale);
}

}  // namespace
}  // namespace tagfleet::slam
