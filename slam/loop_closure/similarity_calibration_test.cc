#include "slam/loop_closure/similarity_calibration.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/loop_closure/motion_model.h"

namespace tagfleet::slam {
namespace {

TEST(CalibrationAccumulatorTest, BinsByTenthsWithOneInLastBin) {
  CalibrationAccumulator acc(0.1);
  EXPECT_EQ(acc.num_bins(), 10);
  EXPECT_EQ(acc.BinOf(0.0), 0);
  EXPECT_EQ(acc.BinOf(0.0999), 0);
  EXPECT_EQ(acc.BinOf(0.1), 1);
  EXPECT_EQ(acc.BinOf(0.95), 9);
  EXPECT_EQ(acc.BinOf(1.0), 9);
  EXPECT_EQ(acc.BinOf(-0.2), 0);
}

TEST(SimilarityCalibrationTest, SecondMomentAboutZeroPerBin) {
  CalibrationAccumulator acc(0.1);
  // Bin 9: deltas (+-0.1, 0, +-0.2) -> E[dx^2] = 0.01, E[dtheta^2] = 0.04, mean 0.
  for (int i = 0; i < 40; ++i) {
    const double sx = (i % 2 == 0) ? 1.0 : -1.0;
    acc.Add(0.93, Eigen::Vector3d(0.1 * sx, 0.0, 0.2 * sx));
  }
  // Bin 2: constant offset (1, 0, 0): second moment 1 although the covariance about the mean is 0.
  for (int i = 0; i < 40; ++i) acc.Add(0.25, Eigen::Vector3d(1.0, 0.0, 0.0));
  CalibrationOptions opt;
  opt.min_pairs_per_bin = 30;
  const auto cal = SimilarityCalibration::Fit(acc, opt);
  ASSERT_EQ(cal.bins().size(), 10u);
  const CalibrationBin& b9 = cal.bins()[9];
  EXPECT_TRUE(b9.usable);
  EXPECT_FALSE(b9.merged);
  EXPECT_EQ(b9.count, 40);
  EXPECT_NEAR(b9.second_moment(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(b9.second_moment(2, 2), 0.04, 1e-12);
  EXPECT_NEAR(b9.second_moment(0, 2), 0.02, 1e-12);
  EXPECT_NEAR(b9.sigma_distance_m(), 0.1, 1e-12);
  EXPECT_NEAR(b9.sigma_angle_rad(), 0.2, 1e-12);
  const CalibrationBin& b2 = cal.bins()[2];
  EXPECT_NEAR(b2.second_moment(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(b2.mean.x(), 1.0, 1e-12);

  const auto cov = cal.CovarianceFor(0.97);
  ASSERT_TRUE(cov.has_value());
  EXPECT_NEAR((*cov)(0, 0), 0.01 + opt.min_sigma_m * opt.min_sigma_m, 1e-12);
  EXPECT_NEAR((*cov)(2, 2), 0.04 + opt.min_sigma_rad * opt.min_sigma_rad, 1e-12);
}

TEST(SimilarityCalibrationTest, SparseBinsPoolLowerNeighboursAndSayWhich) {
  CalibrationAccumulator acc(0.1);
  for (int i = 0; i < 50; ++i) acc.Add(0.75, Eigen::Vector3d(0.5, 0.0, 0.0));
  for (int i = 0; i < 5; ++i) acc.Add(0.85, Eigen::Vector3d(0.1, 0.0, 0.0));
  CalibrationOptions opt;
  opt.min_pairs_per_bin = 30;
  const auto cal = SimilarityCalibration::Fit(acc, opt);
  const CalibrationBin& b8 = cal.bins()[8];
  EXPECT_EQ(b8.count, 5);
  EXPECT_TRUE(b8.merged);
  EXPECT_TRUE(b8.usable);
  EXPECT_EQ(b8.pooled_count, 55);
  EXPECT_NEAR(b8.pooled_lo, 0.7, 1e-12);
  EXPECT_NEAR(b8.pooled_hi, 0.9, 1e-12);
  EXPECT_NEAR(b8.second_moment(0, 0), (50 * 0.25 + 5 * 0.01) / 55.0, 1e-12);
  // Bin 9 is empty: it pools downward as far as needed.
  EXPECT_TRUE(cal.bins()[9].merged);
  EXPECT_TRUE(cal.bins()[9].usable);
}

TEST(SimilarityCalibrationTest, TooFewPairsOverallIsUnusable) {
  CalibrationAccumulator acc(0.1);
  for (int i = 0; i < 10; ++i) acc.Add(0.5, Eigen::Vector3d(0.1, 0.1, 0.0));
  const auto cal = SimilarityCalibration::Fit(acc, CalibrationOptions{});
  for (const auto& b : cal.bins()) EXPECT_FALSE(b.usable);
  EXPECT_FALSE(cal.CovarianceFor(0.5).has_value());
}

TEST(SimilarityCalibrationTest, MergeOfAccumulatorsEqualsOneAccumulator) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0), d(-1.0, 1.0);
  CalibrationAccumulator all(0.1), a(0.1), b(0.1);
  for (int i = 0; i < 2000; ++i) {
    const double s = u(rng);
    const Eigen::Vector3d delta(d(rng), d(rng), d(rng));
    all.Add(s, delta);
    (i % 2 ? a : b).Add(s, delta);
  }
  a.Merge(b);
  for (int k = 0; k < all.num_bins(); ++k) {
    EXPECT_EQ(all.count(k), a.count(k));
    EXPECT_TRUE(all.sum_outer(k).isApprox(a.sum_outer(k), 1e-12));
  }
}

TEST(MotionModelTest, GrowsWithDistanceAndTurnAndScalesWithRelaxation) {
  MotionNoiseModel m;
  m.relaxation = 1.0;
  const Eigen::Matrix3d c0 = OdometryCovariance(Pose2(0, 0, 0), m);
  const Eigen::Matrix3d c1 = OdometryCovariance(Pose2(1.0, 0, 0), m);
  const Eigen::Matrix3d c2 = OdometryCovariance(Pose2(1.0, 0, 0.5), m);
  EXPECT_GT(c0(0, 0), 0.0);
  EXPECT_GT(c0(2, 2), 0.0);
  EXPECT_NEAR(c1(0, 0) - c0(0, 0), m.forward_var_per_m, 1e-15);
  EXPECT_GT(c2(2, 2), c1(2, 2));
  m.relaxation = 3.0;
  EXPECT_TRUE(OdometryCovariance(Pose2(1.0, 0, 0.5), m).isApprox(3.0 * c2, 1e-15));
}

}  // namespace
}  // namespace tagfleet::slam
