#include "method/self_calibration.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "io/calibration_file.h"
#include "io/dataset_test_util.h"
#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

const std::vector<ModelSpec> kSingle1m = {{slam::SimilarityMeasure::kSingle, 1.0}};

class SelfCalibrationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Three passes of the short corridor, the paper's training environment; the surveyed
    // trajectory is taken away, as at a site without one.
    corridor_ = new io::Dataset(testing::Simulated("corridor", 3, 90.0));
    corridor_->ground_truth.clear();
  }
  static void TearDownTestSuite() { delete corridor_; }
  static io::Dataset* corridor_;
};
io::Dataset* SelfCalibrationTest::corridor_ = nullptr;

TEST_F(SelfCalibrationTest, ADatasetWithoutGroundTruthIsAcceptedAndConverges) {
  ASSERT_FALSE(corridor_->has_ground_truth());
  // The ground-truth calibration refuses it...
  EXPECT_EQ(CalibrateDataset(*corridor_, kSingle1m, CalibrateOptions{}).status().code(),
            StatusCode::kFailedPrecondition);
  // ...self-calibration does not.
  SelfCalibrateOptions options;
  options.calibrate.training_dataset = "corridor without ground truth";
  std::vector<int> seen;
  StatusOr<SelfCalibrationResult> r =
      SelfCalibrateDataset(*corridor_, kSingle1m, options,
                           [&](const SelfCalibrationRound& round) { seen.push_back(round.round); });
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->converged) << NotConvergedMessage(*r, options);
  ASSERT_GE(r->rounds.size(), 2u);
  ASSERT_EQ(seen.size(), r->rounds.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<int>(i));
  EXPECT_FALSE(r->rounds[0].change.has_value());
  EXPECT_EQ(r->rounds[0].frames, 1u);
  for (size_t i = 1; i < r->rounds.size(); ++i) {
    ASSERT_TRUE(r->rounds[i].change.has_value());
    EXPECT_GT(r->rounds[i].closures, 0u);
    EXPECT_FALSE(r->rounds[i].truth_error_m.has_value());  // No ground truth to score against.
  }
  EXPECT_LT(*r->rounds.back().change, options.tolerance);
  // Without ground truth the odometry noise keeps its defaults.
  EXPECT_EQ(r->calibration.motion_noise.heading_var_per_m,
            slam::MotionNoiseModel{}.heading_var_per_m);
  EXPECT_EQ(r->calibration.motion_noise.lateral_var_per_m,
            slam::MotionNoiseModel{}.lateral_var_per_m);

  const io::CalibrationSet& set = r->calibration;
  ASSERT_TRUE(set.self_calibration.has_value());
  EXPECT_TRUE(set.self_calibration->converged);
  EXPECT_TRUE(set.self_calibration->holdout);
  EXPECT_EQ(set.self_calibration->rounds, static_cast<int>(r->rounds.size()) - 1);
  EXPECT_EQ(set.training_dataset, "corridor without ground truth");
  ASSERT_EQ(set.models.size(), 1u);
  size_t usable = 0;
  for (const slam::CalibrationBin& b : set.models[0].calibration.bins()) {
    if (!b.usable) continue;
    ++usable;
    EXPECT_TRUE(std::isfinite(b.sigma_distance_m()));
    EXPECT_GT(b.sigma_distance_m(), 0.0);
  }
  EXPECT_GT(usable, 0u);

  // The file records that it was self-calibrated, and reads back.
  io::testing::ScopedTempDir dir;
  const auto path = dir.path() / "self.pb";
  ASSERT_TRUE(io::WriteCalibrationFile(set, path).ok());
  StatusOr<io::CalibrationSet> back = io::ReadCalibrationFile(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_TRUE(back->self_calibration.has_value());
  EXPECT_EQ(back->self_calibration->rounds, set.self_calibration->rounds);
  EXPECT_DOUBLE_EQ(back->self_calibration->last_change, set.self_calibration->last_change);
  EXPECT_DOUBLE_EQ(back->self_calibration->tolerance, options.tolerance);
  EXPECT_TRUE(back->self_calibration->converged);
  EXPECT_DOUBLE_EQ(LargestSigmaChange(set, *back), 0.0);
}

TEST_F(SelfCalibrationTest, StopsAfterMaxRoundsWithTheLastChange) {
  SelfCalibrateOptions options;
  options.max_rounds = 1;
  options.tolerance = 1e-9;
  StatusOr<SelfCalibrationResult> r = SelfCalibrateDataset(*corridor_, kSingle1m, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->converged);
  ASSERT_EQ(r->rounds.size(), 2u);  // Round 0 and the one re-estimation allowed.
  ASSERT_TRUE(r->calibration.self_calibration.has_value());
  EXPECT_FALSE(r->calibration.self_calibration->converged);
  const std::string message = NotConvergedMessage(*r, options);
  EXPECT_NE(message.find("did not converge in 1 round(s)"), std::string::npos) << message;
  EXPECT_NE(message.find(fmt::format("{:.1f}%", 100.0 * *r->rounds.back().change)),
            std::string::npos)
      << message;
}

TEST(SelfCalibrateOptionsTest, RejectsNonsense) {
  SelfCalibrateOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.max_rounds = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.tolerance = 0.0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.holdout_block_m = std::nan("");
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::method
