// The robust pieces of the tag posterior: the detection model's outlier component, the
// `unplaced` state and the trajectory's share of the covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_posterior.h"
#include "slam/tagmap/tagmap_test_util.h"

namespace tagfleet::slam {
namespace {

// One antenna on the 0.25 m, ±8 m grid that reads tags within 2 m to the left.
DetectionModel LeftModel() {
  const double cell = 0.25, half = 8.0;
  const int side = static_cast<int>(2 * half / cell);
  std::vector<std::vector<float>> rate(1, std::vector<float>(side * side));
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const double x = (c + 0.5) * cell - half, y = (r + 0.5) * cell - half;
      const double d = std::hypot(x, y - 1.0);
      rate[0][r * side + c] = static_cast<float>(d < 1.5 && y > 0.0 ? 0.7 : 1e-4);
    }
  }
  return DetectionModel(1, cell, half, 8, rate, 1e-4);
}

TEST(OutlierRateTest, FitRecoversTheMixingShare) {
  // 10 % of the draws come from the outlier component: EM finds about that share.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> grid, outlier;
  for (int i = 0; i < 20000; ++i) {
    const bool is_outlier = u(rng) < 0.1;
    // The grid explains its own draws well (0.5) and the outliers badly (0.001); the outlier
    // component is flat (0.05).
    grid.push_back(is_outlier ? 0.001 : 0.5);
    outlier.push_back(0.05);
  }
  EXPECT_NEAR(FitOutlierRate(grid, outlier), 0.1, 0.01);
  EXPECT_EQ(FitOutlierRate({}, {}), 0.0);
  // Data the grid explains perfectly leaves (almost) no outliers.
  EXPECT_LT(FitOutlierRate(std::vector<double>(100, 0.5), std::vector<double>(100, 0.01)), 1e-3);
}

TEST(OutlierRateTest, MixtureBoundsWhatOneDetectionSaysAgainstAPlace) {
  DetectionModel model = LeftModel();
  const Eigen::Vector2d behind(0.0, -3.0);  // Where the antenna cannot read (rate 1e-4).
  const Eigen::Vector2d front(0.0, 1.0);
  const double plain_behind = model.LogLikelihood(0, behind, 3);
  const double plain_front = model.LogLikelihood(0, front, 3);
  const double plain_none = model.LogLikelihood(0, behind, 0);
  model.SetOutlierRate(0.02);
  EXPECT_DOUBLE_EQ(model.outlier_rate(), 0.02);
  // A detection behind the antenna is far less impossible with the outlier component...
  EXPECT_GT(model.LogLikelihood(0, behind, 3), plain_behind + 5.0);
  // ...while where the grid explains it, little changes, and non-detections not at all.
  EXPECT_NEAR(model.LogLikelihood(0, front, 3), plain_front, 0.05);
  EXPECT_FLOAT_EQ(model.LogLikelihood(0, behind, 0), plain_none);
  // Setting it again rebuilds rather than mixes twice; 0 restores the plain grid.
  const double once = model.LogLikelihood(0, behind, 3);
  model.SetOutlierRate(0.02);
  EXPECT_FLOAT_EQ(model.LogLikelihood(0, behind, 3), once);
  model.SetOutlierRate(0.0);
  EXPECT_FLOAT_EQ(model.LogLikelihood(0, behind, 3), plain_behind);
}

TEST(UnplacedTest, OneInstantIsUnplacedAndAPassIsPlaced) {
  const DetectionModel model = LeftModel();
  const Eigen::Vector2d tag(5.0, 1.0);
  TagPosteriorOptions options;
  options.path_prior_m = 0.0;
  const TagEstimate placed = EstimateTagPosition(testing::StraightPass(model, tag), model, options);
  ASSERT_TRUE(placed.valid);
  EXPECT_FALSE(placed.unplaced);
  EXPECT_GE(placed.places, 2.0);
  // A single inquiry that read it: one place, no position; its estimate is still given.
  TagObservation one;
  one.pose = Pose2(5.0, 0.0, 0.0);
  one.counts = {4};
  const TagEstimate single = EstimateTagPosition(std::vector<TagObservation>{one}, model, options);
  ASSERT_TRUE(single.valid);
  EXPECT_TRUE(single.unplaced);
  EXPECT_DOUBLE_EQ(single.places, 1.0);
  EXPECT_LT((single.mean - one.pose.translation()).norm(), model.ReachM());
  // Many inquiries at one place weigh as one place.
  std::vector<TagObservation> crowd(10, one);
  for (auto& o : crowd) o.weight = 0.1;
  EXPECT_TRUE(EstimateTagPosition(crowd, model, options).unplaced);
  // A radius bound below the placed tag's 95 % radius makes it unplaced too.
  TagPosteriorOptions tight = options;
  tight.unplaced_radius_m = 0.5 * Radius95(placed.covariance);
  EXPECT_TRUE(EstimateTagPosition(testing::StraightPass(model, tag), model, tight).unplaced);
}

TEST(TrajectoryCovarianceTest, PoseVarianceWidensTheTagCovariance) {
  const DetectionModel model = LeftModel();
  const Eigen::Vector2d tag(5.0, 1.0);
  TagPosteriorOptions options;
  options.path_prior_m = 0.0;
  std::vector<TagObservation> obs = testing::StraightPass(model, tag);
  const TagEstimate exact = EstimateTagPosition(obs, model, options);
  for (auto& o : obs) {
    o.position_var_m2 = 0.04;
    o.heading_var_rad2 = 0.01;
  }
  const TagEstimate uncertain = EstimateTagPosition(obs, model, options);
  ASSERT_TRUE(exact.valid && uncertain.valid);
  EXPECT_EQ(exact.trajectory_covariance, Eigen::Matrix2d::Zero());
  // The same posterior; the covariance grows by the mean over the detecting poses of
  // 0.04 + 0.01 d², d their distance to the tag (about 1 m and more).
  EXPECT_EQ(uncertain.mean, exact.mean);
  const Eigen::Matrix2d added = uncertain.covariance - exact.covariance;
  EXPECT_NEAR(added(0, 1), 0.0, 1e-12);
  EXPECT_GT(added(0, 0), 0.04 + 0.01 * 0.9);
  EXPECT_LT(added(0, 0), 0.04 + 0.01 * 4.0);
  EXPECT_NEAR(added(0, 0), uncertain.trajectory_covariance(0, 0), 1e-12);
  EXPECT_NEAR(Radius95(Eigen::Matrix2d::Identity() * 4.0), std::sqrt(5.991 * 4.0), 1e-12);
}

}  // namespace
}  // namespace tagfleet::slam
