#include "slam/core/fingerprint.h"

#include <gtest/gtest.h>

#include "slam/core/odometry.h"

namespace tagfleet::slam {
namespace {

TEST(CanonicalizeTest, SortsMergesAndDropsZeros) {
  SparseCounts c = {{5, 1}, {2, 3}, {5, 2}, {7, 0}, {1, 1}};
  EXPECT_FALSE(IsCanonical(c));
  Canonicalize(c);
  EXPECT_TRUE(IsCanonical(c));
  EXPECT_EQ(c, (SparseCounts{{1, 1}, {2, 3}, {5, 3}}));
}

TEST(FingerprintTest, TotalCount) {
  Fingerprint f;
  f.antennas = {{{0, 2}, {3, 1}}, {}};
  EXPECT_EQ(f.TotalCount(), 3u);
  EXPECT_EQ(f.num_antennas(), 2u);
}

TEST(TrajectoryTest, InterpolatesAndClamps) {
  Trajectory t;
  t.stamps_s = {0.0, 1.0, 3.0};
  t.poses = {Pose2(0, 0, 0), Pose2(1, 0, 0), Pose2(1, 2, M_PI / 2)};
  EXPECT_TRUE(ApproxEqual(t.At(-1.0), t.poses[0]));
  EXPECT_TRUE(ApproxEqual(t.At(5.0), t.poses[2]));
  EXPECT_TRUE(ApproxEqual(t.At(0.5), Pose2(0.5, 0, 0)));
  EXPECT_TRUE(ApproxEqual(t.At(2.0), Pose2(1, 1, M_PI / 4)));
  EXPECT_TRUE(t.Covers(3.0));
  EXPECT_FALSE(t.Covers(3.1));
}

}  // namespace
}  // namespace tagfleet::slam
