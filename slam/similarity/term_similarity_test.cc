#include "slam/similarity/term_similarity.h"

#include <gtest/gtest.h>

#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using testing::Fp;

// Query window Q (2 inquiries) and candidate window C (3 inquiries), two antennas (left, right):
//   q1: (t1:1)          (t2:1)            c1: (t1:2)          (t2:1, t4:3)
//   q2: (t1:1, t3:2)    (t2:1)            c2: (t3:1, t5:4)    ()
//                                         c3: (t1:1)          (t2:2)
std::vector<Fingerprint> QueryWindow() {
  return {Fp({{{1, 1}}, {{2, 1}}}), Fp({{{1, 1}, {3, 2}}, {{2, 1}}})};
}
std::vector<Fingerprint> CandidateWindow() {
  return {Fp({{{1, 2}}, {{2, 1}, {4, 3}}}), Fp({{{3, 1}, {5, 4}}, {}}), Fp({{{1, 1}}, {{2, 2}}})};
}

TEST(TermWeightsTest, WeightsAreTermFrequencies) {
  // Eq. 7: d_Q,l = (t1:2, t3:2), d_Q,r = (t2:2). Eq. 8: w_l = (t1: 2/4, t3: 2/4), w_r = (t2: 2/2).
  const std::vector<Fingerprint> q = QueryWindow();
  const TermWeights w(CombineWindow(WindowOf(q), 0, 1));
  EXPECT_EQ(w.num_antennas(), 2u);
  EXPECT_EQ(w.Weight(0, 1), 0.5);
  EXPECT_EQ(w.Weight(0, 3), 0.5);
  EXPECT_EQ(w.Weight(1, 2), 1.0);
  EXPECT_EQ(w.Weight(0, 2), 0.0);   // Seen only on the other antenna.
  EXPECT_EQ(w.Weight(1, 99), 0.0);  // Never seen.
  EXPECT_EQ(w.Weight(2, 1), 0.0);   // No such antenna.
}

TEST(TermSimilarityTest, TwoAntennasHandComputedQueryWeights) {
  // Query side (eqs. 9–11 with w_Q): q1: s_l = 1·0.5 = 0.5, s_r = 1·1 = 1 -> 0.5
  //                                   q2: s_l = 1·0.5 + 2·0.5 = 1.5, s_r = 1 -> 1.5
  //   s̄_Q = (0.5 + 1.5) / 2 = 1
  // Candidate side, same weights w_Q:
  //   c1: s_l = 2·0.5 = 1,  s_r = 1·1 + 3·0 = 1 -> 1
  //   c2: s_l = 1·0.5 + 4·0 = 0.5, s_r = 0 -> 0
  //   c3: s_l = 1·0.5 = 0.5, s_r = 2·1 = 2 -> 1
  //   s̄_C = (1 + 0 + 1) / 3 = 2/3
  // S_term(Q, C) = (2/3) / 1 = 2/3
  const std::vector<Fingerprint> q = QueryWindow();
  const std::vector<Fingerprint> c = CandidateWindow();
  const CombinedFingerprint cq = CombineWindow(WindowOf(q), 0, 1);
  EXPECT_DOUBLE_EQ(cq.term_self_score, 1.0);
  const TermWeights wq(cq);
  EXPECT_DOUBLE_EQ(wq.MeanScore(WindowOf(c)), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(TermSimilarity(wq, WindowOf(c)), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(TermSimilarity(cq, WindowOf(c)), 2.0 / 3.0);
  EXPECT_EQ(TermSimilarity(wq, WindowOf(q)), 1.0);
}

TEST(TermSimilarityTest, NotSymmetricUnderQueryWeights) {
  // With C as the query: d_C,l = (t1:3, t3:1, t5:4), total 8; d_C,r = (t2:3, t4:3), total 6.
  //   w_l = (t1: 3/8, t3: 1/8, t5: 4/8), w_r = (t2: 1/2, t4: 1/2)
  // s̄_C: c1: s_l = 2·3/8 = 0.75, s_r = 1·0.5 + 3·0.5 = 2 -> 1.5
  //       c2: s_l = 1/8 + 4·4/8 = 2.125, s_r = 0 -> 0
  //       c3: s_l = 3/8, s_r = 2·0.5 = 1 -> 0.375
  //       s̄_C = (1.5 + 0 + 0.375) / 3 = 0.625
  // s̄_Q under w_C: q1: s_l = 3/8, s_r = 1/2 -> 0.1875;  q2: s_l = 3/8 + 2/8 = 5/8, s_r = 1/2 ->
  // 0.3125
  //       s̄_Q = (0.1875 + 0.3125) / 2 = 0.25
  // S_term(C, Q) = 0.25 / 0.625 = 0.4, while S_term(Q, C) = 2/3.
  const std::vector<Fingerprint> q = QueryWindow();
  const std::vector<Fingerprint> c = CandidateWindow();
  const CombinedFingerprint cc = CombineWindow(WindowOf(c), 0, 2);
  EXPECT_DOUBLE_EQ(cc.term_self_score, 0.625);
  EXPECT_DOUBLE_EQ(TermSimilarity(cc, WindowOf(q)), 0.4);
}

TEST(TermSimilarityTest, OwnWeightsReadingComparesSelfScoresOnly) {
  // Each window scored with its own weights: s̄_Q = 1, s̄_C = 0.625 (above), so
  // S = 0.625 / 1 = 0.625 in both directions.
  const std::vector<Fingerprint> q = QueryWindow();
  const std::vector<Fingerprint> c = CandidateWindow();
  const CombinedFingerprint cq = CombineWindow(WindowOf(q), 0, 1);
  const CombinedFingerprint cc = CombineWindow(WindowOf(c), 0, 2);
  EXPECT_DOUBLE_EQ(TermSimilarityOwnWeights(cq, cc), 0.625);
  EXPECT_DOUBLE_EQ(TermSimilarityOwnWeights(cc, cq), 0.625);

  // The reason the query's weights are used: the same window with every tag renamed has the same
  // self score, so its own weights call it identical (1) although it shares no tag with Q.
  // Scored with Q's weights every s_{i,a} is 0, so S_term = 0.
  std::vector<Fingerprint> renamed = q;
  for (Fingerprint& f : renamed)
    for (SparseCounts& a : f.antennas)
      for (TagCount& t : a) t.tag += 100;
  const CombinedFingerprint cr = CombineWindow(WindowOf(renamed), 0, 1);
  EXPECT_EQ(TermSimilarityOwnWeights(cq, cr), 1.0);
  EXPECT_EQ(TermSimilarity(cq, WindowOf(renamed)), 0.0);
}

TEST(TermSimilarityTest, ThreeAntennasHandComputed) {
  // Query: one inquiry (t0:2) | (t1:1) | (t2:1, t3:1)
  //   w = (t0: 1) | (t1: 1) | (t2: 1/2, t3: 1/2);  s̄_Q = 2·1 · 1·1 · (0.5 + 0.5) = 2
  // Candidate: c1 = (t0:1) | (t1:2) | (t2:2)  -> 1 · 2 · 1 = 2
  //            c2 = (t0:1) | (t1:1) | (t9:5)  -> 1 · 1 · 0 = 0
  //   s̄_C = (2 + 0) / 2 = 1
  // S_term = 1 / 2 = 0.5
  const std::vector<Fingerprint> q = {Fp({{{0, 2}}, {{1, 1}}, {{2, 1}, {3, 1}}})};
  const std::vector<Fingerprint> c = {Fp({{{0, 1}}, {{1, 2}}, {{2, 2}}}),
                                      Fp({{{0, 1}}, {{1, 1}}, {{9, 5}}})};
  const CombinedFingerprint cq = CombineWindow(WindowOf(q), 0, 0);
  EXPECT_DOUBLE_EQ(cq.term_self_score, 2.0);
  EXPECT_DOUBLE_EQ(TermSimilarity(cq, WindowOf(c)), 0.5);
}

TEST(TermSimilarityTest, MeanDividesNTermsByN) {
  // Eq. 11 averages the n_t terms i = 0..n_t-1. A candidate made of Q's two inquiries twice has
  // the same mean score (2·(0.5 + 1.5)) / 4 = 1 = s̄_Q, so S_term = 1. Summing n_t + 1 terms, or
  // not dividing, would make the result depend on the window length.
  const std::vector<Fingerprint> q = QueryWindow();
  std::vector<Fingerprint> twice = q;
  twice.insert(twice.end(), q.begin(), q.end());
  EXPECT_EQ(TermSimilarity(CombineWindow(WindowOf(q), 0, 1), WindowOf(twice)), 1.0);
}

TEST(TermSimilarityTest, ProductOverAntennasIsTakenPerInquiry) {
  // Left seen only in a1, right only in a2: both sums are nonempty, but every inquiry has one
  // antenna with score 0, so by eq. 10 before eq. 11 s̄ = 0 and S_term(A, A) = 0 (0/0 is 0).
  const std::vector<Fingerprint> a = {Fp({{{1, 1}}, {}}), Fp({{}, {{2, 1}}})};
  const CombinedFingerprint ca = CombineWindow(WindowOf(a), 0, 1);
  EXPECT_EQ(ca.term_self_score, 0.0);
  EXPECT_EQ(TermSimilarity(ca, WindowOf(a)), 0.0);
}

TEST(TermSimilarityTest, EdgeCasesScoreZero) {
  const std::vector<Fingerprint> q = QueryWindow();
  const CombinedFingerprint cq = CombineWindow(WindowOf(q), 0, 1);
  // Empty candidate window.
  EXPECT_EQ(TermSimilarity(cq, {}), 0.0);
  // Candidate inquiries with another antenna layout.
  const std::vector<Fingerprint> three = {Fp({{{1, 1}}, {{2, 1}}, {{3, 1}}})};
  EXPECT_EQ(TermSimilarity(cq, WindowOf(three)), 0.0);
  // A query antenna that saw nothing: its weights are 0/0, taken as 0, so both scores are 0.
  const std::vector<Fingerprint> blind = {Fp({{{1, 1}}, {}})};
  const CombinedFingerprint cb = CombineWindow(WindowOf(blind), 0, 0);
  EXPECT_EQ(TermSimilarity(cb, WindowOf(q)), 0.0);
  EXPECT_EQ(TermSimilarity(cb, WindowOf(blind)), 0.0);
  // No antennas at all.
  EXPECT_EQ(TermSimilarity(CombinedFingerprint{}, WindowOf(q)), 0.0);
  EXPECT_EQ(TermSimilarityOwnWeights(CombinedFingerprint{}, CombinedFingerprint{}), 0.0);
  EXPECT_EQ(TermSimilarityOwnWeights(cq, CombineWindow(WindowOf(three), 0, 0)), 0.0);
}

TEST(ScoreRatioTest, Eq12) {
  EXPECT_EQ(ScoreRatio(1.0, 4.0), 0.25);  // min 1 / max 4
  EXPECT_EQ(ScoreRatio(4.0, 1.0), 0.25);
  EXPECT_EQ(ScoreRatio(3.0, 3.0), 1.0);
  EXPECT_EQ(ScoreRatio(0.0, 2.0), 0.0);
  EXPECT_EQ(ScoreRatio(0.0, 0.0), 0.0);  // 0/0: no evidence either way.
}

TEST(TermWeightsTest, ResetReusesStorageWithoutStaleEntries) {
  // C's table holds t5 on the left; after Reset to Q (which never saw t5) its weight must be 0.
  const std::vector<Fingerprint> q = QueryWindow();
  const std::vector<Fingerprint> c = CandidateWindow();
  const CombinedFingerprint cq = CombineWindow(WindowOf(q), 0, 1);
  TermWeights w(CombineWindow(WindowOf(c), 0, 2));
  EXPECT_EQ(w.Weight(0, 5), 0.5);
  w.Reset(cq);
  EXPECT_EQ(w.Weight(0, 5), 0.0);
  EXPECT_EQ(w.self_score(), cq.term_self_score);
  EXPECT_DOUBLE_EQ(TermSimilarity(w, WindowOf(c)), 2.0 / 3.0);
}

}  // namespace
}  // namespace tagfleet::slam
