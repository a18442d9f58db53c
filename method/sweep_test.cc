#include "method/sweep.h"

#include <gtest/gtest.h>

#include "method/evaluation.h"
#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

class SweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    calib_ = new io::CalibrationSet(testing::CorridorCalibration(
        {{slam::SimilarityMeasure::kSeq, 1.0}, {slam::SimilarityMeasure::kTerm, 1.0}}));
    datasets_ = new std::vector<SweepDataset>;
    datasets_->push_back({"supermarket", 2, testing::Simulated("supermarket", 2, 50.0)});
    datasets_->push_back({"sparse", 1, testing::Simulated("sparse", 1, 50.0)});
  }
  static void TearDownTestSuite() {
    delete calib_;
    delete datasets_;
  }
  static SweepGrid Grid() {
    SweepGrid g;
    g.measures = {slam::SimilarityMeasure::kSeq, slam::SimilarityMeasure::kTerm};
    g.theta_d_m = {1.0};
    g.theta_s = {0.3, 0.6};
    g.relaxation = {1.0, 8.0};
    return g;
  }
  static io::CalibrationSet* calib_;
  static std::vector<SweepDataset>* datasets_;
};
io::CalibrationSet* SweepTest::calib_ = nullptr;
std::vector<SweepDataset>* SweepTest::datasets_ = nullptr;

// Each sweep row, derived from one detection run, must equal a full evaluate run of its
// configuration.
TEST_F(SweepTest, RowsEqualEvaluateRunsOfTheSameConfiguration) {
  const SweepGrid grid = Grid();
  size_t last_done = 0, total = 0;
  StatusOr<std::vector<SweepRow>> rows =
      RunSweep(*datasets_, *calib_, grid, 2, [&](size_t done, size_t t) {
        EXPECT_EQ(done, last_done + 1);
        last_done = done;
        total = t;
      });
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), datasets_->size() * grid.RunsPerDataset());
  EXPECT_EQ(last_done, rows->size());
  EXPECT_EQ(total, rows->size());
  for (const SweepRow& row : *rows) {
    const SweepDataset& data = row.scenario == "supermarket" ? (*datasets_)[0] : (*datasets_)[1];
    MethodConfig c;
    c.measure = row.measure;
    c.theta_d_m = row.theta_d_m;
    c.theta_s = row.theta_s;
    c.relaxation = row.relaxation;
    c.loop_closure_loss = row.loss;
    StatusOr<EvaluationResult> eval = Evaluate(data.dataset, *calib_, c);
    ASSERT_TRUE(eval.ok()) << eval.status().ToString();
    EXPECT_EQ(row.constraints, eval->closures.size());
    EXPECT_NEAR(row.estimate_error_m, eval->scores.estimate.pooled.mean_m, 1e-6) << c.Describe();
    EXPECT_NEAR(row.odometry_error_m, eval->scores.odometry.pooled.mean_m, 1e-12);
    ASSERT_EQ(row.constraint_error_m().has_value(),
              eval->scores.mean_constraint_error_m().has_value());
    if (row.constraint_error_m()) {
      EXPECT_NEAR(*row.constraint_error_m(), *eval->scores.mean_constraint_error_m(), 1e-12);
    }
  }
}

TEST_F(SweepTest, RowsDoNotDependOnTheThreadCount) {
  auto one = RunSweep(*datasets_, *calib_, Grid(), 1);
  auto two = RunSweep(*datasets_, *calib_, Grid(), 2);
  ASSERT_TRUE(one.ok() && two.ok());
  ASSERT_EQ(one->size(), two->size());
  for (size_t i = 0; i < one->size(); ++i) {
    EXPECT_EQ((*one)[i].scenario, (*two)[i].scenario);
    EXPECT_EQ((*one)[i].theta_s, (*two)[i].theta_s);
    EXPECT_EQ((*one)[i].relaxation, (*two)[i].relaxation);
    EXPECT_EQ((*one)[i].constraints, (*two)[i].constraints);
    EXPECT_EQ((*one)[i].estimate_error_m, (*two)[i].estimate_error_m);
  }
}

TEST_F(SweepTest, MissingModelFailsBeforeAnyWork) {
  SweepGrid grid = Grid();
  grid.theta_d_m = {2.0};
  size_t calls = 0;
  auto rows = RunSweep(*datasets_, *calib_, grid, 2, [&](size_t, size_t) { ++calls; });
  ASSERT_FALSE(rows.ok());
  EXPECT_EQ(rows.status().code(), StatusCode::kNotFound);
  EXPECT_NE(rows.status().message().find("theta_D 2 m"), std::string::npos)
      << rows.status().message();
  EXPECT_EQ(calls, 0u);
}

TEST(SweepAutomaticTest, RunsEachModelAtItsAutomaticThresholdAndFlagsThoseRows) {
  const io::CalibrationSet calib =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSingle, 1.0}});
  const auto choice = ChooseThetaS(MethodConfig{}, calib);
  ASSERT_TRUE(choice.ok()) << choice.status().ToString();
  std::vector<SweepDataset> datasets;
  datasets.push_back({"supermarket", 1, testing::Simulated("supermarket", 1, 40.0)});
  SweepGrid grid;
  grid.measures = {slam::SimilarityMeasure::kSingle};
  grid.theta_d_m = {1.0};
  grid.theta_s = {0.95};  // Above any automatic choice: that one is added.
  auto rows = RunSweep(datasets, calib, grid, 1);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_DOUBLE_EQ((*rows)[0].theta_s, choice->theta_s);
  EXPECT_TRUE((*rows)[0].automatic);
  EXPECT_FALSE((*rows)[1].automatic);

  grid.automatic_threshold = false;
  auto fixed = RunSweep(datasets, calib, grid, 1);
  ASSERT_TRUE(fixed.ok());
  ASSERT_EQ(fixed->size(), 1u);
  EXPECT_FALSE(fixed->front().automatic);
}

TEST(SweepGridTest, ValidateRejectsEmptyAndOutOfRangeDimensions) {
  SweepGrid g;
  EXPECT_TRUE(g.Validate().ok());
  EXPECT_EQ(g.RunsPerDataset(), 3u * 3u * 9u);
  g.theta_s = {};
  EXPECT_FALSE(g.Validate().ok());
  g = SweepGrid{};
  g.theta_s = {1.2};
  EXPECT_FALSE(g.Validate().ok());
  g = SweepGrid{};
  g.relaxation = {0.0};
  EXPECT_FALSE(g.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::method
