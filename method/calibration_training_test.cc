#include "method/calibration_training.h"

#include <gtest/gtest.h>

#include <cmath>

#include "method/calibration_figure.h"
#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

TEST(PaperModelSpecsTest, EveryMeasureAtOneTwoAndThreeMetres) {
  const std::vector<ModelSpec> specs = PaperModelSpecs();
  ASSERT_EQ(specs.size(), 9u);
  for (size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(specs[i].measure, slam::kAllSimilarityMeasures[i / 3]);
    EXPECT_EQ(specs[i].theta_d_m, 1.0 + static_cast<double>(i % 3));
  }
}

class CalibrateDatasetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    corridor_ = new io::Dataset(testing::Simulated("corridor", 2, 60.0));
  }
  static void TearDownTestSuite() { delete corridor_; }
  static io::Dataset* corridor_;
};
io::Dataset* CalibrateDatasetTest::corridor_ = nullptr;

TEST_F(CalibrateDatasetTest, ModelsInSpecOrderWithEveryPairBinned) {
  const std::vector<ModelSpec> specs = {{slam::SimilarityMeasure::kTerm, 2.0},
                                        {slam::SimilarityMeasure::kSingle, 1.0},
                                        {slam::SimilarityMeasure::kSeq, 1.0}};
  CalibrateOptions options;
  options.training_dataset = "corridor-test";
  options.exclusion_m = 7.5;
  size_t calls = 0;
  StatusOr<io::CalibrationSet> set =
      CalibrateDataset(*corridor_, specs, options, [&](const ModelDone& d) {
        ++calls;
        EXPECT_EQ(d.done, calls);
        EXPECT_EQ(d.total, specs.size());
      });
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_EQ(calls, specs.size());
  EXPECT_EQ(set->training_dataset, "corridor-test");
  ASSERT_EQ(set->models.size(), specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    const io::CalibrationModel& m = set->models[i];
    EXPECT_EQ(m.measure, specs[i].measure);
    EXPECT_EQ(m.theta_d_m, specs[i].theta_d_m);
    EXPECT_EQ(m.exclusion_m, 7.5);
    EXPECT_GT(m.num_pairs, 0);
    ASSERT_EQ(m.calibration.bins().size(), 10u);  // Bins of 0.1.
    int64_t pairs = 0;
    for (const slam::CalibrationBin& b : m.calibration.bins()) {
      pairs += b.count;
      // A bin is usable exactly when it, or it with the neighbours it borrowed, has enough pairs.
      EXPECT_EQ(b.usable, b.pooled_count >= m.min_pairs_per_bin);
      EXPECT_EQ(b.merged, b.pooled_count != b.count);
    }
    // With an antenna mirror (the simulator writes antennas.csv) each pair is binned once, under
    // the hypothesis that scored higher.
    ASSERT_TRUE(m.mirrored.has_value());
    for (const slam::CalibrationBin& b : m.mirrored->bins()) pairs += b.count;
    EXPECT_EQ(pairs, m.num_pairs);
    EXPECT_FALSE(FormatModelTable(m).empty());
  }
  // Motion noise learned from the same runs: finite, non-negative variance rates.
  const slam::MotionNoiseModel& mn = set->motion_noise;
  for (double v :
       {mn.forward_var_per_m, mn.lateral_var_per_m, mn.heading_var_per_rad, mn.heading_var_per_m}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0);
  }
}

TEST_F(CalibrateDatasetTest, ThreadCountDoesNotChangeTheModels) {
  const std::vector<ModelSpec> specs = {{slam::SimilarityMeasure::kSeq, 1.0},
                                        {slam::SimilarityMeasure::kSeq, 2.0}};
  CalibrateOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = CalibrateDataset(*corridor_, specs, one);
  auto b = CalibrateDataset(*corridor_, specs, two);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t i = 0; i < specs.size(); ++i) {
    const auto& ba = a->models[i].calibration.bins();
    const auto& bb = b->models[i].calibration.bins();
    ASSERT_EQ(ba.size(), bb.size());
    for (size_t k = 0; k < ba.size(); ++k) {
      EXPECT_EQ(ba[k].count, bb[k].count);
      EXPECT_EQ(ba[k].second_moment, bb[k].second_moment);
    }
  }
}

TEST_F(CalibrateDatasetTest, SparseBinsAreMergedOrMarkedUnusable) {
  CalibrateOptions options;
  // More pairs per bin than the short run gives the high bins: they must borrow or give up.
  options.fit.min_pairs_per_bin = 5000;
  auto set = CalibrateDataset(*corridor_, {{slam::SimilarityMeasure::kSeq, 1.0}}, options);
  ASSERT_TRUE(set.ok());
  int merged = 0;
  for (const auto& b : set->models[0].calibration.bins()) {
    if (b.count < options.fit.min_pairs_per_bin) {
      EXPECT_TRUE(b.merged || !b.usable);
      merged += b.merged;
    }
  }
  EXPECT_GT(merged, 0);
  const std::string table = FormatModelTable(set->models[0]);
  EXPECT_NE(table.find("merged"), std::string::npos) << table;
}

TEST_F(CalibrateDatasetTest, RejectsBadInput) {
  io::Dataset no_truth = *corridor_;
  no_truth.ground_truth.clear();
  auto a = CalibrateDataset(no_truth, PaperModelSpecs(), {});
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_FALSE(CalibrateDataset(*corridor_, {}, {}).ok());
  EXPECT_FALSE(CalibrateDataset(*corridor_, {{slam::SimilarityMeasure::kSeq, -1.0}}, {}).ok());
  CalibrateOptions zero_threads;
  zero_threads.threads = 0;
  EXPECT_FALSE(CalibrateDataset(*corridor_, PaperModelSpecs(), zero_threads).ok());
}

TEST_F(CalibrateDatasetTest, FigureShowsBothSigmasAndThePaperExample) {
  auto set = CalibrateDataset(*corridor_, {{slam::SimilarityMeasure::kSeq, 3.0}}, {});
  ASSERT_TRUE(set.ok());
  const std::string svg = RenderCalibrationFigure(set->models[0]);
  EXPECT_EQ(svg.rfind("<svg", 0) == 0 || svg.rfind("<?xml", 0) == 0, true);
  EXPECT_NE(svg.find("sigma distance"), std::string::npos);
  EXPECT_NE(svg.find("sigma angle"), std::string::npos);
  EXPECT_NE(svg.find("paper: 0.14 m"), std::string::npos);
  EXPECT_NE(svg.find("paper: 0.15 rad"), std::string::npos);
}

}  // namespace
}  // namespace tagfleet::method
