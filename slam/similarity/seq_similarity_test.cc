#include "slam/similarity/seq_similarity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using testing::Fp;

TEST(SeqSimilarityTest, TwoAntennasHandComputed) {
  // Window A (2 inquiries)          Window B (3 inquiries)
  //   (t1:1)        (t2:1)            (t1:3)   (t2:1, t4:1)
  //   (t1:1, t3:2)  ()                (t3:1)   ()
  //                                   ()       (t4:1)
  // d_A,l = (t1:2, t3:2)   d_A,r = (t2:1)
  // d_B,l = (t1:3, t3:1)   d_B,r = (t2:1, t4:2)
  // left:  (2·3 + 2·1) / (√8 · √10) = 8 / √80 = 2/√5
  // right: (1·1) / (1 · √5)          = 1/√5
  // S_seq = 2/5 = 0.4. With the means of eq. 5 (d_A / 2, d_B / 3) the cosines are the same.
  const std::vector<Fingerprint> a = {Fp({{{1, 1}}, {{2, 1}}}), Fp({{{1, 1}, {3, 2}}, {}})};
  const std::vector<Fingerprint> b = {Fp({{{1, 3}}, {{2, 1}, {4, 1}}}), Fp({{{3, 1}}, {}}),
                                      Fp({{}, {{4, 1}}})};
  const CombinedFingerprint ca = CombineWindow(WindowOf(a), 0, 1);
  const CombinedFingerprint cb = CombineWindow(WindowOf(b), 0, 2);
  EXPECT_NEAR(SeqSimilarity(ca, cb), 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(SeqSimilarity(ca, cb), SeqSimilarity(cb, ca));
  EXPECT_EQ(SeqSimilarity(ca, ca), 1.0);
}

TEST(SeqSimilarityTest, ThreeAntennasHandComputed) {
  // Window A: (t0:1) (t1:1) (t2:1)  and  (t0:1) (t1:1) (t3:1)
  //   d_A = (t0:2) | (t1:2) | (t2:1, t3:1)
  // Window B: (t0:7) (t1:1, t4:1) (t2:1)
  // a0: 14 / (2·7) = 1;  a1: 2 / (2·√2) = 1/√2;  a2: 1 / (√2·1) = 1/√2
  // S_seq = 1 · 1/√2 · 1/√2 = 0.5
  const std::vector<Fingerprint> a = {Fp({{{0, 1}}, {{1, 1}}, {{2, 1}}}),
                                      Fp({{{0, 1}}, {{1, 1}}, {{3, 1}}})};
  const std::vector<Fingerprint> b = {Fp({{{0, 7}}, {{1, 1}, {4, 1}}, {{2, 1}}})};
  EXPECT_NEAR(SeqSimilarity(CombineWindow(WindowOf(a), 0, 1), CombineWindow(WindowOf(b), 5, 5)),
              0.5, 1e-15);
}

TEST(SeqSimilarityTest, AntennaEmptyOverTheWholeWindowScoresZero) {
  // The right antenna saw nothing in any inquiry of A, so |d_A,r| = 0 and the product is 0, also
  // against itself; one detection anywhere in the window is enough to make it comparable.
  const std::vector<Fingerprint> a = {Fp({{{1, 1}}, {}}), Fp({{{2, 1}}, {}})};
  const std::vector<Fingerprint> b = {Fp({{{1, 1}}, {}}), Fp({{{2, 1}}, {{3, 1}}})};
  const CombinedFingerprint ca = CombineWindow(WindowOf(a), 0, 1);
  const CombinedFingerprint cb = CombineWindow(WindowOf(b), 0, 1);
  EXPECT_EQ(SeqSimilarity(ca, cb), 0.0);
  EXPECT_EQ(SeqSimilarity(ca, ca), 0.0);
  EXPECT_EQ(SeqSimilarity(cb, cb), 1.0);
}

TEST(SeqSimilarityTest, IncomparableLayoutsScoreZero) {
  const std::vector<Fingerprint> two = {Fp({{{1, 1}}, {{2, 1}}})};
  const std::vector<Fingerprint> three = {Fp({{{1, 1}}, {{2, 1}}, {{3, 1}}})};
  const CombinedFingerprint c2 = CombineWindow(WindowOf(two), 0, 0);
  const CombinedFingerprint c3 = CombineWindow(WindowOf(three), 0, 0);
  EXPECT_EQ(SeqSimilarity(c2, c3), 0.0);
  EXPECT_EQ(SeqSimilarity(CombinedFingerprint{}, CombinedFingerprint{}), 0.0);
}

}  // namespace
}  // namespace tagfleet::slam
