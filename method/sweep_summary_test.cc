#include "method/sweep_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace tagfleet::method {
namespace {

SweepRow Row(const std::string& scenario, uint64_t seed, double theta_s, double error,
             size_t constraints, double ce_sum, size_t ce_n) {
  SweepRow r;
  r.scenario = scenario;
  r.seed = seed;
  r.measure = slam::SimilarityMeasure::kTerm;
  r.theta_d_m = 1.0;
  r.theta_s = theta_s;
  r.relaxation = 4.0;
  r.odometry_error_m = 1.0 + seed;
  r.estimate_error_m = error;
  r.constraints = constraints;
  r.constraint_error_sum_m = ce_sum;
  r.constraints_with_truth = ce_n;
  r.detection_ms_median = static_cast<double>(seed);
  r.detection_ms_max = 10.0 * seed;
  return r;
}

size_t Lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(SummarizeTest, MeansSampleStdAndPooledConstraintError) {
  const std::vector<SweepRow> rows = {
      Row("a", 1, 0.3, 0.2, 10, 2.0, 10), Row("a", 2, 0.3, 0.4, 30, 3.0, 30),
      Row("a", 3, 0.3, 0.6, 0, 0.0, 0), Row("a", 1, 0.5, 0.9, 0, 0.0, 0)};
  const std::vector<SummaryRow> s = Summarize(rows);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].theta_s, 0.3);
  EXPECT_EQ(s[0].runs, 3u);
  EXPECT_NEAR(s[0].estimate_error_mean_m, 0.4, 1e-12);
  EXPECT_NEAR(s[0].estimate_error_std_m, 0.2, 1e-12);  // Sample std of 0.2, 0.4, 0.6.
  EXPECT_NEAR(s[0].estimate_error_max_m, 0.6, 1e-12);
  EXPECT_NEAR(s[0].odometry_error_mean_m, 3.0, 1e-12);
  EXPECT_NEAR(s[0].constraints_mean, 40.0 / 3.0, 1e-12);
  // Every constraint counts once: (2 + 3) / 40, not the mean of 0.2 and 0.1.
  ASSERT_TRUE(s[0].constraint_error_mean_m.has_value());
  EXPECT_NEAR(*s[0].constraint_error_mean_m, 5.0 / 40.0, 1e-12);
  EXPECT_EQ(s[0].detection_ms_median, 2.0);
  EXPECT_EQ(s[0].detection_ms_max, 30.0);
  EXPECT_EQ(s[1].runs, 1u);
  EXPECT_EQ(s[1].estimate_error_std_m, 0.0);
  EXPECT_FALSE(s[1].constraint_error_mean_m.has_value());
}

TEST(RecommendTest, LowestMeanWinsAndTiesGoToTheSmallerSpread) {
  std::vector<SummaryRow> s(4);
  s[0].scenario = "supermarket";
  s[0].estimate_error_mean_m = 0.50;
  s[0].estimate_error_std_m = 0.01;
  s[1].scenario = "supermarket";
  s[1].estimate_error_mean_m = 0.40;
  s[1].estimate_error_std_m = 0.20;
  s[2].scenario = "supermarket";
  s[2].estimate_error_mean_m = 0.403;
  s[2].estimate_error_std_m = 0.05;
  s[3].scenario = "sparse";
  s[3].estimate_error_mean_m = 0.10;
  EXPECT_EQ(Recommend(s, "supermarket", 0.005), &s[2]);
  EXPECT_EQ(Recommend(s, "supermarket", 0.0), &s[1]);
  EXPECT_EQ(Recommend(s, "sparse"), &s[3]);
  EXPECT_EQ(Recommend(s, "corridor"), nullptr);
}

TEST(RecommendAcrossTest, LowestWorstScenarioWinsAmongConfigurationsRunEverywhere) {
  std::vector<SummaryRow> s(5);
  for (SummaryRow& r : s) r.theta_d_m = 1.0;
  // Configuration A (theta_S 0.2): 0.10 / 0.40; B (0.3): 0.20 / 0.25; C (0.4): supermarket only.
  s[0] = s[1] = s[2] = s[3] = s[4];
  s[0].scenario = "supermarket", s[0].theta_s = 0.2, s[0].estimate_error_mean_m = 0.10;
  s[1].scenario = "sparse", s[1].theta_s = 0.2, s[1].estimate_error_mean_m = 0.40;
  s[2].scenario = "supermarket", s[2].theta_s = 0.3, s[2].estimate_error_mean_m = 0.20;
  s[3].scenario = "sparse", s[3].theta_s = 0.3, s[3].estimate_error_mean_m = 0.25;
  s[4].scenario = "supermarket", s[4].theta_s = 0.4, s[4].estimate_error_mean_m = 0.01;
  const auto pick = RecommendAcross(s, {"supermarket", "sparse"});
  ASSERT_EQ(pick.size(), 2u);
  EXPECT_EQ(pick[0], &s[2]);
  EXPECT_EQ(pick[1], &s[3]);
  EXPECT_EQ(RecommendAcross(s, {"supermarket"}).at(0), &s[4]);
  EXPECT_TRUE(RecommendAcross(s, {"supermarket", "corridor"}).empty());
  // Within the tie margin the smaller worst-scenario spread wins: A' (0.252 worst, std 0.01).
  s[0].estimate_error_mean_m = 0.252;
  s[0].estimate_error_std_m = 0.01;
  s[1].estimate_error_mean_m = 0.10;
  s[1].estimate_error_std_m = 0.01;
  s[2].estimate_error_std_m = s[3].estimate_error_std_m = 0.05;
  EXPECT_EQ(RecommendAcross(s, {"supermarket", "sparse"}, 0.005).at(0), &s[0]);
  EXPECT_EQ(RecommendAcross(s, {"supermarket", "sparse"}, 0.0).at(0), &s[2]);
  EXPECT_TRUE(RecommendAcross(s, {}).empty());
}

TEST(SweepCsvTest, OneLinePerRowAndAHeader) {
  std::vector<SweepRow> rows = {Row("a", 1, 0.3, 0.2, 10, 2.0, 10), Row("a", 2, 0.3, 0.4, 0, 0, 0)};
  rows[1].odometry_error_m = std::nan("");
  const std::string csv = FormatSweepCsv(rows);
  EXPECT_EQ(Lines(csv), 3u);
  EXPECT_EQ(csv.rfind("scenario,seed,measure,theta_d_m,theta_s,", 0), 0u);
  EXPECT_NE(csv.find("a,1,term,1,0.3,4,none,2,0.2,10,0.2,"), std::string::npos) << csv;
  // Unknown values are empty fields, not "nan".
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(Lines(FormatSummaryCsv(Summarize(rows))), 2u);
}

}  // namespace
}  // namespace tagfleet::method
