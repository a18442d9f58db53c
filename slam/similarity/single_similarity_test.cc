#include "slam/similarity/single_similarity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using testing::Fp;

TEST(CosineTest, HandComputed) {
  // a = (t1:2, t2:1), b = (t1:1, t2:2, t4:2)
  // dot = 2·1 + 1·2 = 4, |a|² = 4 + 1 = 5, |b|² = 1 + 4 + 4 = 9
  // cos = 4 / (√5 · 3) = 0.596284793999944
  const SparseCounts a = {{1, 2}, {2, 1}};
  const SparseCounts b = {{1, 1}, {2, 2}, {4, 2}};
  EXPECT_NEAR(Cosine(a, b), 4.0 / (3.0 * std::sqrt(5.0)), 1e-15);
  EXPECT_NEAR(Cosine(a, b), 0.596284793999944, 1e-14);
  EXPECT_DOUBLE_EQ(Cosine(a, b), Cosine(b, a));
  EXPECT_EQ(Cosine(a, a), 1.0);
}

TEST(CosineTest, DisjointAndEmpty) {
  const SparseCounts a = {{1, 2}, {2, 1}};
  EXPECT_EQ(Cosine(a, {{3, 5}}), 0.0);
  // A zero vector has no direction: defined as 0 on either or both sides.
  EXPECT_EQ(Cosine(a, {}), 0.0);
  EXPECT_EQ(Cosine({}, a), 0.0);
  EXPECT_EQ(Cosine({}, {}), 0.0);
}

TEST(CosineTest, LargeCountsDoNotOverflow) {
  // With 4·10^9 per tag the squares (1.6·10^19) already exceed int64; in double:
  // dot = 1.6e19, |a|² = 3.2e19, |b|² = 1.6e19, cos = 1.6e19 / √(5.12e38) = 1/√2.
  const SparseCounts a = {{1, 4000000000u}, {2, 4000000000u}};
  const SparseCounts b = {{1, 4000000000u}};
  EXPECT_NEAR(Cosine(a, b), 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(Cosine(a, a), 1.0);
}

TEST(SingleSimilarityTest, TwoAntennasHandComputed) {
  // left:  cos = 4 / (3√5)                           (as in CosineTest.HandComputed)
  // right: a = (t3:1), b = (t3:2, t5:2): dot = 2, |a| = 1, |b| = √8, cos = 2/√8 = 1/√2
  // S_single = 4 / (3√5 · √2) = 4 / (3√10) = 0.421637021355784
  const Fingerprint f = Fp({{{1, 2}, {2, 1}}, {{3, 1}}});
  const Fingerprint g = Fp({{{1, 1}, {2, 2}, {4, 2}}, {{3, 2}, {5, 2}}});
  EXPECT_NEAR(SingleSimilarity(f, g), 4.0 / (3.0 * std::sqrt(10.0)), 1e-15);
  EXPECT_NEAR(SingleSimilarity(f, g), 0.421637021355784, 1e-14);
  EXPECT_DOUBLE_EQ(SingleSimilarity(f, g), SingleSimilarity(g, f));
}

TEST(SingleSimilarityTest, ThreeAntennasHandComputed) {
  // a0: (t0:1) vs (t0:5)                 cos = 5 / (1·5) = 1
  // a1: (t1:3, t2:4) vs (t1:4, t2:3)     cos = (12 + 12) / (5·5) = 0.96
  // a2: (t5:1, t6:1) vs (t6:1, t7:1)     cos = 1 / (√2·√2) = 0.5
  // S_single = 1 · 0.96 · 0.5 = 0.48
  const Fingerprint f = Fp({{{0, 1}}, {{1, 3}, {2, 4}}, {{5, 1}, {6, 1}}});
  const Fingerprint g = Fp({{{0, 5}}, {{1, 4}, {2, 3}}, {{6, 1}, {7, 1}}});
  EXPECT_NEAR(SingleSimilarity(f, g), 0.48, 1e-15);
}

TEST(SingleSimilarityTest, EmptyAntennaMakesTheProductZero) {
  const Fingerprint f = Fp({{{1, 2}}, {}});
  const Fingerprint g = Fp({{{1, 2}}, {{3, 1}}});
  EXPECT_EQ(SingleSimilarity(f, g), 0.0);  // Empty on one side.
  EXPECT_EQ(SingleSimilarity(f, f), 0.0);  // Empty on both sides.
  EXPECT_EQ(SingleSimilarity(g, g), 1.0);
}

TEST(SingleSimilarityTest, IncomparableLayoutsScoreZero) {
  const Fingerprint two = Fp({{{1, 2}}, {{3, 1}}});
  const Fingerprint three = Fp({{{1, 2}}, {{3, 1}}, {{4, 1}}});
  EXPECT_EQ(SingleSimilarity(two, three), 0.0);
  EXPECT_EQ(SingleSimilarity(three, two), 0.0);
  // The product over no antennas would be 1; there is nothing to compare, so 0.
  EXPECT_EQ(SingleSimilarity(Fingerprint{}, Fingerprint{}), 0.0);
}

TEST(SingleSimilarityTest, GivenNormsGiveTheSameValueBitForBit) {
  // Random fingerprints on two antennas with overlapping tag ranges and counts up to 10^6, some
  // antennas empty: every value must equal the two-argument form exactly.
  std::mt19937 rng(5);
  auto random_fp = [&] {
    Fingerprint f;
    f.antennas.resize(2);
    for (SparseCounts& counts : f.antennas) {
      const int n = std::uniform_int_distribution<int>(0, 40)(rng);
      for (int i = 0; i < n; ++i) {
        const auto tag = static_cast<TagIndex>(std::uniform_int_distribution<int>(0, 60)(rng));
        const auto count = std::uniform_int_distribution<uint32_t>(1, 1000000)(rng);
        counts.push_back({tag, count});
      }
      Canonicalize(counts);
    }
    return f;
  };
  int nonzero = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Fingerprint f = random_fp(), g = random_fp();
    const std::vector<double> nf = AntennaSquaredNorms(f), ng = AntennaSquaredNorms(g);
    const double want = SingleSimilarity(f, g);
    ASSERT_EQ(SingleSimilarity(f, nf, g, ng), want) << trial;
    ASSERT_EQ(SingleSimilarity(g, ng, f, nf), SingleSimilarity(g, f)) << trial;
    nonzero += want > 0.0;
  }
  EXPECT_GT(nonzero, 1000) << "most pairs must share tags for the comparison to mean something";
  const Fingerprint two = Fp({{{1, 2}}, {{3, 1}}});
  const Fingerprint three = Fp({{{1, 2}}, {{3, 1}}, {{4, 1}}});
  EXPECT_EQ(SingleSimilarity(two, AntennaSquaredNorms(two), three, AntennaSquaredNorms(three)),
            0.0);
  EXPECT_EQ(AntennaSquaredNorms(three), (std::vector<double>{4.0, 1.0, 1.0}));
}

}  // namespace
}  // namespace tagfleet::slam
