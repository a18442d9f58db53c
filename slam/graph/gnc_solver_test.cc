#include "slam/graph/gnc_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "slam/graph/closure_guard.h"
#include "slam/graph/graph_test_util.h"

namespace tagfleet::slam {
namespace {

struct Laps : testing::SquareLaps {
  Laps() : SquareLaps(3, 5) {}
  void CloseEveryLap(uint32_t step) {
    for (uint32_t i = 0; i < kPerLap; i += step) {
      EXPECT_TRUE(Close(i, i + kPerLap).ok());
      EXPECT_TRUE(Close(i + 2, i + 2 + 2 * kPerLap).ok());
    }
  }
};

OptimizerOptions Robust() { return testing::CauchyOptions(); }

TEST(TlsWeightTest, IsOneZeroAndContinuousBetween) {
  const double c2 = 16.27;
  for (double mu : {1e-3, 0.1, 1.0, 10.0}) {
    EXPECT_EQ(TlsWeight(0.0, c2, mu), 1.0);
    EXPECT_EQ(TlsWeight(mu / (mu + 1) * c2 * 0.999, c2, mu), 1.0);
    EXPECT_EQ(TlsWeight((mu + 1) / mu * c2 * 1.001, c2, mu), 0.0);
    // Continuous at both ends of the transition band.
    EXPECT_NEAR(TlsWeight(mu / (mu + 1) * c2 * 1.0001, c2, mu), 1.0, 1e-3);
    EXPECT_NEAR(TlsWeight((mu + 1) / mu * c2 * 0.9999, c2, mu), 0.0, 1e-3);
    double last = 1.0;
    for (double r2 = 0.0; r2 < 100.0; r2 += 0.5) {
      const double w = TlsWeight(r2, c2, mu);
      EXPECT_LE(w, last + 1e-12);
      last = w;
    }
  }
  EXPECT_EQ(TlsWeight(std::nan(""), c2, 1.0), 0.0);
  EXPECT_FALSE(GncOptions{.mu_factor = 1.0}.Validate().ok());
  EXPECT_FALSE(GncOptions{.chi2_bound = -1.0}.Validate().ok());
}

TEST(GncSolverTest, KeepsEveryConsistentClosure) {
  Laps laps;
  laps.CloseEveryLap(4);
  auto r = SolveWithGncTls(laps.graph, Robust());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->rejected.empty());
  EXPECT_LT(laps.MeanError(r->solve.estimates), 0.5 * laps.MeanError(laps.graph.Estimates()));
  for (size_t i = 0; i < laps.graph.num_edges(); ++i) EXPECT_EQ(r->weights[i], 1.0);
}

TEST(GncSolverTest, RejectsFlippedClosuresAndAnAgreeingGroupButNeverOdometry) {
  Laps laps;
  laps.CloseEveryLap(4);
  Laps clean = laps;
  const size_t first_wrong = laps.graph.num_edges();
  // Right place, heading wrong by pi.
  for (uint32_t i : {6u, 26u, 46u, 66u})
    ASSERT_TRUE(laps.Close(i, i + Laps::kPerLap, Pose2(0, 0, M_PI)).ok());
  // Two groups of closures that agree with each other: lap 2's side 2 mapped onto lap 1's side 0
  // (10 m away), and lap 3's side 1 onto lap 1's side 3.
  for (uint32_t k = 41; k < 59; k += 2) ASSERT_TRUE(laps.Close(k - 40, k + Laps::kPerLap).ok());
  for (uint32_t k = 21; k < 39; k += 2) ASSERT_TRUE(laps.Close(k + 40, k + 2 * Laps::kPerLap).ok());
  const size_t wrong = laps.graph.num_edges() - first_wrong;

  auto plain = Solve(laps.graph, Robust());
  auto gnc = SolveWithGncTls(laps.graph, Robust());
  auto reference = Solve(clean.graph, Robust());
  ASSERT_TRUE(plain.ok() && gnc.ok() && reference.ok());
  std::vector<size_t> rejected = gnc->rejected;
  std::sort(rejected.begin(), rejected.end());
  ASSERT_EQ(rejected.size(), wrong);
  for (size_t k = 0; k < wrong; ++k) EXPECT_EQ(rejected[k], first_wrong + k);
  for (size_t i = 0; i < laps.graph.num_edges(); ++i) {
    if (laps.graph.edges()[i].kind == EdgeKind::kOdometry) {
      EXPECT_EQ(gnc->weights[i], 1.0);
    }
  }
  EXPECT_GT(gnc->steps, 0);
  const double clean_error = laps.MeanError(reference->estimates);
  EXPECT_LE(laps.MeanError(gnc->solve.estimates), 1.1 * clean_error + 0.01);
  EXPECT_GT(laps.MeanError(plain->estimates), laps.MeanError(gnc->solve.estimates));
}

TEST(GncSolverTest, IsDeterministic) {
  Laps laps;
  laps.CloseEveryLap(8);
  for (uint32_t k = 41; k < 59; k += 3) ASSERT_TRUE(laps.Close(k - 40, k + Laps::kPerLap).ok());
  auto a = SolveWithGncTls(laps.graph, Robust());
  auto b = SolveWithGncTls(laps.graph, Robust());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->rejected, b->rejected);
  EXPECT_EQ(a->steps, b->steps);
  ASSERT_EQ(a->solve.estimates.size(), b->solve.estimates.size());
  for (size_t i = 0; i < a->solve.estimates.size(); ++i)
    EXPECT_EQ(a->solve.estimates[i].x_m, b->solve.estimates[i].x_m);
}

}  // namespace
}  // namespace tagfleet::slam
