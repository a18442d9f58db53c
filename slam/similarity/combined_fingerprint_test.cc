#include "slam/similarity/combined_fingerprint.h"

#include <gtest/gtest.h>

#include <limits>

#include "slam/similarity/test_fingerprints.h"

namespace tagfleet::slam {
namespace {

using testing::Fp;

TEST(CombineWindowTest, SumsScalarsAndSelfScoreHandComputed) {
  // Two inquiries, oldest first (left, right):
  //   a1: (t1:1)          (t2:1)
  //   a2: (t1:1, t3:2)    ()
  // Eq. 7: d_l = (t1:2, t3:2), total 4, |d_l|² = 4 + 4 = 8; d_r = (t2:1), total 1, |d_r|² = 1.
  // Self score, weights w_l = (t1: 2/4, t3: 2/4), w_r = (t2: 1):
  //   a1: s_l = 1·0.5 = 0.5, s_r = 1·1 = 1 -> 0.5;  a2: s_l = 0.5 + 2·0.5 = 1.5, s_r = 0 -> 0
  //   s̄ = (0.5 + 0) / 2 = 0.25
  const std::vector<Fingerprint> window = {Fp({{{1, 1}}, {{2, 1}}}), Fp({{{1, 1}, {3, 2}}, {}})};
  const CombinedFingerprint c = CombineWindow(WindowOf(window), 10, 11);
  EXPECT_EQ(c.oldest_seq, 10u);
  EXPECT_EQ(c.newest_seq, 11u);
  EXPECT_EQ(c.n, 2u);
  ASSERT_EQ(c.num_antennas(), 2u);
  EXPECT_EQ(c.antennas[0].sums, (SparseCounts{{1, 2}, {3, 2}}));
  EXPECT_EQ(c.antennas[0].total, 4u);
  EXPECT_EQ(c.antennas[0].squared_norm, 8.0);
  EXPECT_EQ(c.antennas[1].sums, (SparseCounts{{2, 1}}));
  EXPECT_EQ(c.antennas[1].total, 1u);
  EXPECT_EQ(c.antennas[1].squared_norm, 1.0);
  EXPECT_DOUBLE_EQ(c.term_self_score, 0.25);
  EXPECT_EQ(c.path_length_m, 0.0);
}

TEST(CombineWindowTest, SumsAreClampedNotWrapped) {
  // 3·10^9 + 3·10^9 = 6·10^9 does not fit in 32 bits; it is clamped to 2^32 - 1.
  const std::vector<Fingerprint> window = {Fp({{{7, 3000000000u}}}), Fp({{{7, 3000000000u}}})};
  const CombinedFingerprint c = CombineWindow(WindowOf(window), 0, 1);
  EXPECT_EQ(c.antennas[0].sums, (SparseCounts{{7, std::numeric_limits<uint32_t>::max()}}));
  EXPECT_EQ(c.antennas[0].total, uint64_t{std::numeric_limits<uint32_t>::max()});
}

TEST(CombineWindowTest, EmptyWindowHasNothingToScore) {
  const CombinedFingerprint c = CombineWindow({}, 3, 3);
  EXPECT_EQ(c.n, 0u);
  EXPECT_EQ(c.num_antennas(), 0u);
  EXPECT_EQ(c.term_self_score, 0.0);
}

TEST(UpdateSumScalarsTest, RecomputesFromSums) {
  // total = 3 + 4 = 7, |d|² = 9 + 16 = 25.
  CombinedAntenna a;
  a.sums = {{1, 3}, {9, 4}};
  UpdateSumScalars(a);
  EXPECT_EQ(a.total, 7u);
  EXPECT_EQ(a.squared_norm, 25.0);
}

}  // namespace
}  // namespace tagfleet::slam
