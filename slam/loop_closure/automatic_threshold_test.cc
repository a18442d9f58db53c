#include "slam/loop_closure/automatic_threshold.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tagfleet::slam {
namespace {

// `n` pairs at `similarity`, `flipped` of them with the true heading opposite the hypothesis.
void AddPairs(CalibrationAccumulator& acc, double similarity, int n, int flipped) {
  for (int i = 0; i < n; ++i)
    acc.Add(similarity, Eigen::Vector3d(0.1, 0.0, i < flipped ? M_PI - 0.1 : 0.05));
}

SimilarityCalibration Fit(const CalibrationAccumulator& acc) {
  return SimilarityCalibration::Fit(acc, CalibrationOptions{});
}

TEST(ChooseThresholdTest, LowestEdgeAboveWhichHeadingsAgree) {
  CalibrationAccumulator acc(0.1);
  AddPairs(acc, 0.05, 1000, 450);  // Unrelated places: headings at random.
  for (double s = 0.15; s < 1.0; s += 0.1) AddPairs(acc, s, 100, 0);
  const auto t = ChooseThreshold(Fit(acc));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_NEAR(t->theta_s, 0.1, 1e-12);
  EXPECT_EQ(t->pairs, 900);
  EXPECT_DOUBLE_EQ(t->heading_precision, 1.0);
}

TEST(ChooseThresholdTest, PrecisionCountsEveryPairAboveTheEdge) {
  CalibrationAccumulator acc(0.1);
  AddPairs(acc, 0.05, 1000, 500);
  AddPairs(acc, 0.15, 100, 30);  // Alone 70 %: the edge 0.1 fails.
  AddPairs(acc, 0.25, 100, 1);   // From 0.2 up: 1 flipped in 800 pairs, 99.9 %.
  for (double s = 0.35; s < 1.0; s += 0.1) AddPairs(acc, s, 100, 0);
  const auto t = ChooseThreshold(Fit(acc));
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_NEAR(t->theta_s, 0.2, 1e-12);
  EXPECT_NEAR(t->heading_precision, 799.0 / 800.0, 1e-12);

  AutomaticThresholdOptions strict;
  strict.min_heading_precision = 1.0;
  const auto s = ChooseThreshold(Fit(acc), strict);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->theta_s, 0.3, 1e-12);
}

TEST(ChooseThresholdTest, RefusesAModelWithoutHeadingStatistics) {
  CalibrationAccumulator acc(0.1);
  for (double s = 0.05; s < 1.0; s += 0.1) AddPairs(acc, s, 100, 0);
  std::vector<CalibrationBin> bins = Fit(acc).bins();
  for (CalibrationBin& b : bins) b.heading_agrees = 0;  // As read from a format-1 file.
  const auto t = ChooseThreshold(SimilarityCalibration(bins, 0.01, 0.005));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(t.status().message().find("recalibrate"), std::string::npos);
}

TEST(ChooseThresholdTest, NotFoundWhenNoEdgeMeetsTheBound) {
  CalibrationAccumulator acc(0.1);
  for (double s = 0.05; s < 1.0; s += 0.1) AddPairs(acc, s, 100, 40);
  const auto t = ChooseThreshold(Fit(acc));
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kNotFound);
  EXPECT_NE(t.status().message().find("fixed theta_S"), std::string::npos);
}

TEST(ChooseThresholdTest, RejectsABoundOutsideTheUnitInterval) {
  AutomaticThresholdOptions o;
  o.min_heading_precision = 0.0;
  EXPECT_FALSE(o.Validate().ok());
  o.min_heading_precision = 1.5;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::slam
