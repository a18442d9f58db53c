#include "method/sweep_tables.h"

#include <gtest/gtest.h>

namespace tagfleet::method {
namespace {

SummaryRow Row(slam::SimilarityMeasure m, double theta_d, double theta_s, double error) {
  SummaryRow r;
  r.scenario = "supermarket";
  r.measure = m;
  r.theta_d_m = theta_d;
  r.theta_s = theta_s;
  r.relaxation = 4.0;
  r.runs = 2;
  r.estimate_error_mean_m = error;
  r.estimate_error_std_m = error / 10.0;
  r.constraints_mean = 100.0 * theta_s;
  return r;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(SweepTablesTest, BestRowPerMeasureAndThetaD) {
  const std::vector<SummaryRow> s = {Row(slam::SimilarityMeasure::kSeq, 1.0, 0.3, 0.5),
                                     Row(slam::SimilarityMeasure::kSeq, 1.0, 0.5, 0.25),
                                     Row(slam::SimilarityMeasure::kTerm, 1.0, 0.3, 0.75)};
  const std::string t = FormatBestTable(s, "supermarket");
  EXPECT_EQ(Count(t, "\n"), 4u);  // Header, rule, two rows.
  EXPECT_NE(t.find("| S_seq | 1 m | 0.5 | 4 | none | 0.250 | 0.025 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| S_term | 1 m | 0.3 |"), std::string::npos) << t;
  EXPECT_EQ(t.find("0.500"), std::string::npos);  // Not the best seq row.
}

TEST(SweepTablesTest, ThresholdTableHasOneColumnPerThreshold) {
  const std::vector<SummaryRow> s = {Row(slam::SimilarityMeasure::kSeq, 1.0, 0.3, 0.5),
                                     Row(slam::SimilarityMeasure::kSeq, 1.0, 0.5, 0.25),
                                     Row(slam::SimilarityMeasure::kSeq, 3.0, 0.5, 0.125)};
  FigureSlice slice;
  slice.scenario = "supermarket";
  slice.theta_d_m = {1.0, 3.0};
  const std::string t = FormatThresholdTable(s, slice, TableValue::kErrorMeanStd);
  EXPECT_NE(t.find("| measure | theta_D | 0.3 | 0.5 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| S_seq | 1 m | 0.500 ± 0.050 | 0.250 ± 0.025 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| S_seq | 3 m | | 0.125 ± 0.013 |"), std::string::npos) << t;
  const std::string c = FormatThresholdTable(s, slice, TableValue::kConstraints);
  EXPECT_NE(c.find("| 30.0 | 50.0 |"), std::string::npos) << c;
  const std::string e = FormatThresholdTable(s, slice, TableValue::kConstraintError);
  EXPECT_EQ(Count(e, " - |"), 3u) << e;  // No constraint errors in these rows.
}

TEST(SweepTablesTest, AutomaticThresholdBesideTheBestFixedOne) {
  std::vector<SummaryRow> s = {Row(slam::SimilarityMeasure::kSingle, 1.0, 0.1, 0.26),
                               Row(slam::SimilarityMeasure::kSingle, 1.0, 0.2, 0.25),
                               Row(slam::SimilarityMeasure::kSeq, 1.0, 0.3, 0.5)};
  EXPECT_EQ(FormatAutomaticTable(s, "supermarket"), "") << "no automatic rows, no table";
  s[0].automatic = true;
  const std::string t = FormatAutomaticTable(s, "supermarket");
  EXPECT_EQ(Count(t, "\n"), 3u);  // Header, rule, the single row; seq had no automatic row.
  EXPECT_NE(t.find("| S_single | 1 m | 4 | none | 0.000 | 0.1 | 0.260 ± 0.026 | 0.000 | 0.2 | "
                   "0.250 ± 0.025 | 0.000 | +0.010 |"),
            std::string::npos)
      << t;
}

}  // namespace
}  // namespace tagfleet::method
