// Invariants of the three measures over many random fingerprints (fixed seeds).

#include <gtest/gtest.h>

#include <random>

#include "slam/similarity/combined_fingerprint.h"
#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"
#include "slam/similarity/term_similarity.h"
#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using testing::AllAntennasNonEmpty;
using testing::RandomFingerprint;
using testing::Scaled;

constexpr int kCases = 3000;

std::vector<Fingerprint> RandomWindow(std::mt19937& rng, size_t num_antennas, size_t max_n) {
  std::uniform_int_distribution<size_t> n(1, max_n);
  std::vector<Fingerprint> w(n(rng));
  for (Fingerprint& f : w) f = RandomFingerprint(rng, num_antennas);
  return w;
}

// The window's sums as one fingerprint.
Fingerprint SumsOf(const CombinedFingerprint& c) {
  Fingerprint f;
  for (const CombinedAntenna& a : c.antennas) f.antennas.push_back(a.sums);
  return f;
}

bool AllSumsNonEmpty(const CombinedFingerprint& c) { return AllAntennasNonEmpty(SumsOf(c)); }

std::vector<uint32_t> RandomFactors(std::mt19937& rng, size_t num_antennas) {
  std::uniform_int_distribution<uint32_t> factor(2, 9);
  std::vector<uint32_t> factors(num_antennas);
  for (uint32_t& c : factors) c = factor(rng);
  return factors;
}

TEST(SimilarityPropertiesTest, SingleRangeSelfSymmetryAndScale) {
  std::mt19937 rng(1);
  for (int i = 0; i < kCases; ++i) {
    const size_t num_antennas = 1 + static_cast<size_t>(i % 4);
    const Fingerprint f = RandomFingerprint(rng, num_antennas);
    const Fingerprint g = RandomFingerprint(rng, num_antennas);
    const double s = SingleSimilarity(f, g);
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    ASSERT_EQ(s, SingleSimilarity(g, f));
    ASSERT_EQ(SingleSimilarity(f, f), AllAntennasNonEmpty(f) ? 1.0 : 0.0);
    // Eq. 3 is invariant to scaling each antenna's counts by its own positive factor.
    ASSERT_NEAR(SingleSimilarity(Scaled(f, RandomFactors(rng, num_antennas)), g), s, 1e-12);
  }
}

TEST(SimilarityPropertiesTest, SeqRangeSelfSymmetryAndScale) {
  std::mt19937 rng(2);
  for (int i = 0; i < kCases; ++i) {
    const size_t num_antennas = 1 + static_cast<size_t>(i % 4);
    const std::vector<Fingerprint> wa = RandomWindow(rng, num_antennas, 6);
    const std::vector<Fingerprint> wb = RandomWindow(rng, num_antennas, 6);
    const CombinedFingerprint a = CombineWindow(WindowOf(wa), 0, wa.size() - 1);
    const CombinedFingerprint b = CombineWindow(WindowOf(wb), 0, wb.size() - 1);
    const double s = SeqSimilarity(a, b);
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    ASSERT_EQ(s, SeqSimilarity(b, a));
    ASSERT_EQ(SeqSimilarity(a, a), AllSumsNonEmpty(a) ? 1.0 : 0.0);
    // Eqs. 5–6 are the cosine of the sums: S_seq is S_single of the summed fingerprints ...
    ASSERT_NEAR(s, SingleSimilarity(SumsOf(a), SumsOf(b)), 1e-12);
    // ... and for one-inquiry windows it is S_single of the inquiries.
    const CombinedFingerprint a1 = CombineWindow(WindowOf({wa.front()}), 0, 0);
    const CombinedFingerprint b1 = CombineWindow(WindowOf({wb.front()}), 0, 0);
    ASSERT_NEAR(SeqSimilarity(a1, b1), SingleSimilarity(wa.front(), wb.front()), 1e-12);
    // Repeating every inquiry doubles d and n and leaves the mean, hence S_seq, unchanged.
    std::vector<Fingerprint> twice = wa;
    twice.insert(twice.end(), wa.begin(), wa.end());
    ASSERT_NEAR(SeqSimilarity(CombineWindow(WindowOf(twice), 0, 0), b), s, 1e-12);
  }
}

TEST(SimilarityPropertiesTest, TermRangeSelfAndScale) {
  std::mt19937 rng(3);
  TermWeights reused;  // Reset for every case: must behave like a fresh object.
  int nonzero = 0;
  for (int i = 0; i < kCases; ++i) {
    const size_t num_antennas = 1 + static_cast<size_t>(i % 4);
    const std::vector<Fingerprint> wa = RandomWindow(rng, num_antennas, 6);
    const std::vector<Fingerprint> wb = RandomWindow(rng, num_antennas, 6);
    const CombinedFingerprint a = CombineWindow(WindowOf(wa), 0, wa.size() - 1);
    const CombinedFingerprint b = CombineWindow(WindowOf(wb), 0, wb.size() - 1);
    reused.Reset(a);
    const double s = TermSimilarity(reused, WindowOf(wb));
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    ASSERT_EQ(s, TermSimilarity(a, WindowOf(wb)));
    nonzero += s > 0.0;
    // S_term(F, F) is exactly 1 whenever the window has a positive score, else 0 (0/0).
    ASSERT_EQ(TermSimilarity(reused, WindowOf(wa)), a.term_self_score > 0.0 ? 1.0 : 0.0);
    ASSERT_GE(a.term_self_score, 0.0);
    // Weights are normalised (eq. 8) and scores are homogeneous of degree (number of antennas)
    // in the counts, so scaling all counts of both windows by one factor leaves eq. 12 unchanged.
    const uint32_t c = 2 + static_cast<uint32_t>(i % 5);
    const std::vector<uint32_t> factors(num_antennas, c);
    std::vector<Fingerprint> sa, sb;
    for (const Fingerprint& f : wa) sa.push_back(Scaled(f, factors));
    for (const Fingerprint& f : wb) sb.push_back(Scaled(f, factors));
    ASSERT_NEAR(TermSimilarity(CombineWindow(WindowOf(sa), 0, 0), WindowOf(sb)), s, 1e-12);
    // The own-weights reading is symmetric and in [0, 1].
    const double own = TermSimilarityOwnWeights(a, b);
    ASSERT_EQ(own, TermSimilarityOwnWeights(b, a));
    ASSERT_GE(own, 0.0);
    ASSERT_LE(own, 1.0);
  }
  EXPECT_GT(nonzero, kCases / 4);  // The random cases are not all trivially 0.
}

TEST(SimilarityPropertiesTest, LargeCountsStayInRange) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<uint32_t> big(1u << 28, 1u << 31);
  for (int i = 0; i < 500; ++i) {
    Fingerprint f = RandomFingerprint(rng, 2, 16, 0.0);
    Fingerprint g = RandomFingerprint(rng, 2, 16, 0.0);
    for (Fingerprint* x : {&f, &g})
      for (SparseCounts& a : x->antennas)
        for (TagCount& t : a) t.count = big(rng);
    const std::vector<Fingerprint> wf = {f, f}, wg = {g};
    const CombinedFingerprint cf = CombineWindow(WindowOf(wf), 0, 1);
    for (double s : {SingleSimilarity(f, g), SeqSimilarity(cf, CombineWindow(WindowOf(wg), 0, 0)),
                     TermSimilarity(cf, WindowOf(wg))}) {
      ASSERT_GE(s, 0.0);
      ASSERT_LE(s, 1.0);
    }
    ASSERT_EQ(SingleSimilarity(f, f), 1.0);
    ASSERT_EQ(SeqSimilarity(cf, cf), 1.0);
    ASSERT_EQ(TermSimilarity(cf, WindowOf(wf)), 1.0);
  }
}

}  // namespace
}  // namespace tagfleet::slam
