#include "sim/rfid_sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/layout.h"
#include "slam/core/fingerprint.h"

namespace tagfleet::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

RfidSensorParams Params() { return RfidSensorParams::TwoPairsAt45Degrees(); }

TEST(RfidSensorModelTest, FreeSpaceLossFollowsFriis) {
  const double f = 866.5e6;
  // 20 log10(4 pi / lambda) at 1 m, lambda = c / f = 0.346 m.
  EXPECT_NEAR(FreeSpacePathLossDb(1.0, f), 31.2, 0.05);
  EXPECT_NEAR(FreeSpacePathLossDb(4.0, f) - FreeSpacePathLossDb(2.0, f), 6.02, 0.01);
}

TEST(RfidSensorModelTest, ReaderPatternIsThreeDbDownAtHalfTheBeamwidth) {
  const RfidSensorParams p = Params();
  EXPECT_DOUBLE_EQ(ReaderAntennaGainDb(0.0, p), 0.0);
  EXPECT_NEAR(ReaderAntennaGainDb(0.5 * p.reader_beamwidth_rad, p), -3.0, 1e-12);
  EXPECT_DOUBLE_EQ(ReaderAntennaGainDb(M_PI, p), -p.reader_front_to_back_db);
}

TEST(RfidSensorModelTest, DipoleReceivesNothingAlongItsAxis) {
  EXPECT_NEAR(DipolePatternDb(M_PI / 2), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(DipolePatternDb(0.0), -30.0);
  double previous = DipolePatternDb(0.0);
  for (double a = 1.0; a <= 90.0; a += 1.0) {
    const double g = DipolePatternDb(a * kDeg);
    EXPECT_GE(g, previous);
    previous = g;
  }
}

TEST(RfidSensorModelTest, DetectionProbabilityFallsWithRangeAndAngle) {
  const RfidSensorParams p = Params();
  LinkGeometry g;
  g.mounting_loss_db = 3.0;
  double previous = 1.0;
  for (double r = 0.5; r <= 12.0; r += 0.25) {
    g.range_m = r;
    const double pd = RoundDetectionProbability(g, p);
    EXPECT_LE(pd, previous + 1e-15) << r;
    previous = pd;
  }
  EXPECT_DOUBLE_EQ(previous, 0.0);  // beyond the maximum read range
  g.range_m = 3.0;
  previous = 1.0;
  for (double a = 0.0; a <= 180.0; a += 5.0) {
    g.off_boresight_rad = a * kDeg;
    const double pd = RoundDetectionProbability(g, p);
    EXPECT_LE(pd, previous + 1e-15) << a;
    previous = pd;
  }
}

TEST(RfidSensorModelTest, ReadsAreLikelyNearAndRareFarOrBehindTheProduct) {
  const RfidSensorParams p = Params();
  LinkGeometry near_front;
  near_front.range_m = 2.0;
  near_front.mounting_loss_db = 3.0;
  EXPECT_GT(RoundDetectionProbability(near_front, p), 0.85);
  LinkGeometry behind = near_front;
  behind.facing_cos = -1.0;
  behind.penetration_loss_db = 10.0;
  EXPECT_LT(RoundDetectionProbability(behind, p), 0.1);
  LinkGeometry far = near_front;
  far.range_m = 9.0;
  far.off_boresight_rad = M_PI;
  const double p_far = RoundDetectionProbability(far, p);
  EXPECT_GT(p_far, 0.0);  // a reflection may still reach it
  EXPECT_LT(p_far, 0.001);
  LinkGeometry along_axis = near_front;
  along_axis.dipole_angle_rad = 0.0;
  EXPECT_LT(RoundDetectionProbability(along_axis, p), RoundDetectionProbability(near_front, p));
}

// A 10 m x 6 m room with one shelf block in the middle and tags on walls at robot height.
struct Room {
  Layout layout;
  std::vector<SimTag> tags;

  Room() {
    layout.floor = {0, 0, 10, 6};
    layout.obstacles.push_back({"shelf", {4.5, 2.5, 5.5, 3.5}, 10.0});
    auto add = [&](double x, double y, Eigen::Vector3d facing) {
      SimTag t;
      t.epc = MakeEpc(9, tags.size());
      t.position_m = {x, y, 0.75};
      t.facing = facing;
      t.dipole_axis = {0, 0, 1};
      if (std::abs(facing.x()) < 0.5) t.dipole_axis = {1, 0, 0};
      tags.push_back(t);
    };
    add(1.5, 5.9, {0, -1, 0});  // 0: ahead-left of a robot at (0.5, 3) facing +x
    add(1.5, 0.1, {0, 1, 0});   // 1: ahead-right
    add(7.0, 3.0, {-1, 0, 0});  // 2: straight ahead behind the shelf
    add(3.5, 3.0, {-1, 0, 0});  // 3: straight ahead in the open
  }
};

TEST(RfidSensorModelTest, PairsSeeTheirOwnSideAndShelvesBlock) {
  const Room room;
  const RfidSensorModel model(Params(), room.layout, room.tags);
  const std::vector<slam::Pose2> poses(4, slam::Pose2(0.5, 3.0, 0.0));
  Rng rng = MakeStream(1, "rfid");
  double seen[2][4] = {};
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const slam::Fingerprint fp = model.Inquire(poses, rng, nullptr);
    ASSERT_EQ(fp.num_antennas(), 2u);
    for (size_t a = 0; a < 2; ++a) {
      ASSERT_TRUE(slam::IsCanonical(fp.antennas[a]));
      for (const auto& tc : fp.antennas[a]) {
        ASSERT_LE(tc.count, 2u * static_cast<uint32_t>(model.params().rounds_per_antenna));
        seen[a][tc.tag] += tc.count;
      }
    }
  }
  EXPECT_GT(seen[0][0], 3.0 * seen[1][0]);                              // left tag: left pair
  EXPECT_GT(seen[1][1], 3.0 * seen[0][1]);                              // right tag: right pair
  EXPECT_GT(seen[0][3] + seen[1][3], 3.0 * (seen[0][2] + seen[1][2]));  // the shelf blocks
}

TEST(RfidSensorModelTest, InquiryIsDeterministicGivenTheStream) {
  const Room room;
  const RfidSensorModel model(Params(), room.layout, room.tags);
  const std::vector<slam::Pose2> poses(4, slam::Pose2(0.5, 3.0, 0.0));
  Rng a = MakeStream(5, "rfid"), b = MakeStream(5, "rfid");
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(model.Inquire(poses, a, nullptr), model.Inquire(poses, b, nullptr));
  }
}

TEST(RfidSensorModelTest, InquiryDetectionRateMatchesTheRoundProbability) {
  const Room room;
  RfidSensorParams p = Params();
  p.antennas.resize(1);  // the lower left antenna only
  const RfidSensorModel model(p, room.layout, room.tags);
  const slam::Pose2 pose(0.5, 3.0, 0.0);
  const LinkGeometry g = model.Geometry(AntennaInMap(pose, p.antennas[0]), room.tags[0]);
  const double expected = RoundDetectionProbability(g, p) * p.rounds_per_antenna;
  Rng rng = MakeStream(2, "rfid");
  double sum = 0.0;
  const int n = 4000;
  ReadStats stats;
  for (int i = 0; i < n; ++i) {
    const slam::Fingerprint fp = model.Inquire({pose}, rng, &stats);
    for (const auto& tc : fp.antennas[0]) {
      if (tc.tag == 0) sum += tc.count;
    }
  }
  EXPECT_NEAR(sum / n, expected, 0.05 * p.rounds_per_antenna);
  EXPECT_GT(stats.reads, 0u);
}

}  // namespace
}  // namespace tagfleet::sim
