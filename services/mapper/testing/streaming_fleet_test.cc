#include "services/mapper/testing/streaming_fleet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "services/mapper/data_dir.h"
#include "services/mapper/mapper_core.h"
#include "services/mapper/testing/feed.h"
#include "services/mapper/testing/test_dirs.h"

namespace tagfleet::mapper::testing {
namespace {

StreamingFleetOptions Small() {
  StreamingFleetOptions o;
  o.robots = 8;
  o.duration_s = 120.0;
  o.aisles = 12;
  o.initial_aisles = 3;
  o.aisle_length_m = 12.0;
  o.explore_seconds = 60.0;
  o.frontier_lap_share = 0.5;
  return o;
}

TEST(StreamingFleetTest, GlobalPublishOrderAndSeqFromOnePerRobot) {
  StreamingFleet fleet(Small());
  std::map<std::string, uint64_t> last_seq;
  std::map<std::string, double> odometry_stamp;
  double last_stamp = -1;
  bool last_inquiry = true;
  size_t messages = 0, inquiries = 0;
  while (auto m = fleet.Next()) {
    ++messages;
    ASSERT_GE(m->stamp_s(), last_stamp);
    if (m->stamp_s() == last_stamp) {
      EXPECT_TRUE(m->is_inquiry() || !last_inquiry);
    }
    last_stamp = m->stamp_s();
    last_inquiry = m->is_inquiry();
    EXPECT_EQ(m->seq, ++last_seq[m->robot()]) << m->robot();
    if (m->is_inquiry()) {
      ++inquiries;
      // Each inquiry follows its robot's odometry of the same stamp.
      EXPECT_EQ(m->seq % 2, 0u);
      EXPECT_EQ(odometry_stamp[m->robot()], m->stamp_s());
      EXPECT_EQ(std::get<slam::Inquiry>(m->body).fingerprint.num_antennas(), 2u);
    } else {
      EXPECT_EQ(m->seq % 2, 1u);
      odometry_stamp[m->robot()] = m->stamp_s();
    }
  }
  EXPECT_EQ(messages, fleet.total_messages());
  EXPECT_EQ(inquiries, fleet.total_inquiries());
  EXPECT_EQ(inquiries, 8u * 1200u);
  EXPECT_EQ(last_seq.size(), 8u);
  EXPECT_FALSE(fleet.Next().has_value());
}

TEST(StreamingFleetTest, DeterministicForASeed) {
  StreamingFleet a(Small()), b(Small());
  StreamingFleetOptions other = Small();
  other.seed = 2;
  StreamingFleet c(other);
  bool differs = false;
  for (int i = 0; i < 4000; ++i) {
    auto ma = a.Next(), mb = b.Next(), mc = c.Next();
    ASSERT_TRUE(ma && mb && mc);
    ASSERT_EQ(ma->seq, mb->seq);
    ASSERT_EQ(ma->is_inquiry(), mb->is_inquiry());
    if (ma->is_inquiry()) {
      ASSERT_EQ(std::get<slam::Inquiry>(ma->body), std::get<slam::Inquiry>(mb->body));
      differs = differs || std::get<slam::Inquiry>(ma->body) != std::get<slam::Inquiry>(mc->body);
    } else {
      const auto& pa = std::get<slam::OdometrySample>(ma->body).pose;
      const auto& pb = std::get<slam::OdometrySample>(mb->body).pose;
      ASSERT_EQ(pa.x_m, pb.x_m);
      ASSERT_EQ(pa.y_m, pb.y_m);
      ASSERT_EQ(pa.theta_rad, pb.theta_rad);
    }
  }
  EXPECT_TRUE(differs);
}

// Every read is of a tag (at its current position) within range, on the antenna's side; the
// site grows while exploring; aisles are driven both ways; tags move at the configured rate.
TEST(StreamingFleetTest, ReadsFollowTagsSiteGrowsAislesBothWaysTagsMove) {
  StreamingFleetOptions o = Small();
  o.moving_tag_share_per_h = 1.0;  // Of ~800 tags: ~27 moves in 120 s.
  StreamingFleet fleet(o);
  std::map<int, std::set<int>> directions;  // Aisle -> signs of dy driven in it.
  int visited_early = -1;
  size_t reads = 0, empty = 0;
  while (auto m = fleet.Next()) {
    const size_t robot = std::stoul(m->robot().substr(1)) - 1;
    const slam::Pose2& p = fleet.truth(robot);
    if (!m->is_inquiry()) {
      const double aisle = p.x_m / o.aisle_pitch_m;
      if (std::abs(aisle - std::round(aisle)) < 1e-6 && p.y_m > 0 && p.y_m < o.aisle_length_m)
        directions[static_cast<int>(std::round(aisle))].insert(std::sin(p.theta_rad) > 0 ? 1 : -1);
      if (visited_early < 0 && m->stamp_s() >= 10.0) visited_early = fleet.visited_aisles();
      continue;
    }
    const auto& f = std::get<slam::Inquiry>(m->body).fingerprint;
    if (f.antennas[0].empty() && f.antennas[1].empty()) ++empty;
    for (size_t a = 0; a < 2; ++a) {
      for (const slam::TagCount& tc : f.antennas[a]) {
        ++reads;
        const double dx = fleet.tag_x(tc.tag) - p.x_m, dy = fleet.tag_y(tc.tag) - p.y_m;
        ASSERT_LE(std::hypot(dx, dy), 2.5);
        const double lateral = -std::sin(p.theta_rad) * dx + std::cos(p.theta_rad) * dy;
        EXPECT_EQ(lateral > 0, a == 0);
      }
    }
  }
  EXPECT_GT(reads, fleet.total_inquiries() * 5);
  EXPECT_LT(empty, fleet.total_inquiries() / 50);
  EXPECT_EQ(fleet.open_aisles(), o.aisles);
  EXPECT_LE(visited_early, 6);
  EXPECT_EQ(fleet.visited_aisles(), o.aisles);
  int both_ways = 0;
  for (const auto& [aisle, signs] : directions) both_ways += signs.size() == 2;
  EXPECT_GE(both_ways, o.aisles / 2);
  EXPECT_GT(fleet.tag_moves(), 10u);
  EXPECT_LT(fleet.tag_moves(), 60u);
}

// The mapper consumes it as it does SyntheticFleet: every message is applied, robots revisit
// each other's places (loop closures).
TEST(StreamingFleetTest, MapperIngestsIt) {
  StreamingFleetOptions o = Small();
  o.duration_s = 60.0;
  StreamingFleet fleet(o);
  TempDir dir("streaming-fleet");
  MapperOptions options;
  options.data_dir = (dir.path() / "data").string();
  options.calibration_path = WriteSyntheticCalibration(dir.path());
  for (size_t i = 0; i < fleet.robot_names().size(); ++i)
    options.config.start_poses.push_back({fleet.robot_names()[i], fleet.start_poses()[i]});
  auto setup = PrepareDataDir(options);
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  auto core = MapperCore::Open(*setup, CoreOptions{});
  ASSERT_TRUE(core.ok()) << core.status().ToString();
  while (auto m = fleet.Next())
    ASSERT_EQ(OfferAndApply(**core, *m, fleet.tags()), OfferOutcome::kReady);
  const CoreStats s = (*core)->Stats();
  EXPECT_EQ(s.inquiries_applied, fleet.total_inquiries());
  EXPECT_EQ(s.robots, 8u);
  EXPECT_GT(s.loop_closures, 100u);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_TRUE((*core)->Close().ok());
}

}  // namespace
}  // namespace tagfleet::mapper::testing
