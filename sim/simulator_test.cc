#include "sim/simulator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "io/dataset.h"
#include "io/dataset_compare.h"

namespace tagfleet::sim {
namespace {

SimulationResult RunSim(const std::string& scenario, uint64_t seed, std::optional<int> robots = {},
                        std::optional<double> length_m = {}, bool noise_free = false) {
  SimulationOptions o;
  o.scenario = scenario;
  o.seed = seed;
  o.robots = robots;
  o.length_m = length_m;
  o.noise_free_odometry = noise_free;
  StatusOr<SimulationResult> r = Simulate(o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

template <typename T>
std::vector<T> OfRobot(const std::vector<T>& all, const std::string& robot) {
  std::vector<T> out;
  for (const T& x : all) {
    if (x.robot == robot) out.push_back(x);
  }
  return out;
}

bool SamePoses(const std::vector<slam::StampedPose>& a, const std::vector<slam::StampedPose>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].stamp_s != b[i].stamp_s || !slam::ApproxEqual(a[i].pose, b[i].pose, 0.0, 0.0)) {
      return false;
    }
  }
  return true;
}

TEST(SimulatorTest, SameSeedGivesTheSameDataset) {
  const SimulationResult a = RunSim("supermarket", 11, {}, 60.0);
  const SimulationResult b = RunSim("supermarket", 11, {}, 60.0);
  EXPECT_EQ(io::DatasetDifference(a.dataset, b.dataset), "");
}

TEST(SimulatorTest, DifferentSeedsGiveDifferentDatasets) {
  const SimulationResult a = RunSim("supermarket", 11, {}, 60.0);
  const SimulationResult b = RunSim("supermarket", 12, {}, 60.0);
  EXPECT_NE(io::DatasetDifference(a.dataset, b.dataset), "");
}

TEST(SimulatorTest, AddingARobotDoesNotChangeTheOthers) {
  const SimulationResult two = RunSim("warehouse", 3, 2, 40.0);
  const SimulationResult three = RunSim("warehouse", 3, 3, 40.0);
  for (const std::string robot : {"r1", "r2"}) {
    EXPECT_TRUE(
        SamePoses(OfRobot(two.dataset.odometry, robot), OfRobot(three.dataset.odometry, robot)));
    EXPECT_TRUE(SamePoses(OfRobot(two.dataset.ground_truth, robot),
                          OfRobot(three.dataset.ground_truth, robot)));
    EXPECT_EQ(OfRobot(two.dataset.inquiries, robot), OfRobot(three.dataset.inquiries, robot));
  }
  EXPECT_EQ(three.dataset.Robots(), (std::vector<std::string>{"r1", "r2", "r3"}));
}

TEST(SimulatorTest, EveryRobotsOdometryStartsAtIdentityAtItsOwnStartPose) {
  const SimulationResult r = RunSim("warehouse", 5, 3, 60.0);
  const io::Dataset& ds = r.dataset;
  std::vector<slam::Pose2> starts;
  for (const std::string& robot : ds.Robots()) {
    const slam::Trajectory odom = ds.OdometryOf(robot), truth = ds.GroundTruthOf(robot);
    ASSERT_FALSE(odom.empty());
    EXPECT_TRUE(slam::ApproxEqual(odom.poses.front(), slam::Pose2::Identity(), 0.0, 0.0));
    EXPECT_EQ(odom.stamps_s, truth.stamps_s);  // ground truth at the odometry rate
    for (size_t k = 1; k < odom.stamps_s.size(); ++k) {
      ASSERT_GT(odom.stamps_s[k], odom.stamps_s[k - 1]);
    }
    for (const slam::Pose2& s : starts) {
      EXPECT_GT((s.translation() - truth.poses.front().translation()).norm(), 1.0);
    }
    starts.push_back(truth.poses.front());
  }
}

TEST(SimulatorTest, NoiseFreeOdometryIsGroundTruthInTheOdomFrame) {
  const SimulationResult r = RunSim("supermarket", 4, 2, 80.0, true);
  for (const std::string& robot : r.dataset.Robots()) {
    const slam::Trajectory odom = r.dataset.OdometryOf(robot);
    const slam::Trajectory truth = r.dataset.GroundTruthOf(robot);
    const slam::Pose2 origin_inv = truth.poses.front().Inverse();
    for (size_t k = 0; k < odom.size(); ++k) {
      ASSERT_TRUE(slam::ApproxEqual(odom.poses[k], origin_inv * truth.poses[k], 1e-6, 1e-8));
    }
  }
}

TEST(SimulatorTest, SupermarketMatchesThePapersFirstEnvironment) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const SimulationResult r = RunSim("supermarket", seed);
    const SimulationSummary& s = r.summary;
    EXPECT_EQ(s.tags, 420u);
    EXPECT_EQ(r.dataset.tag_truth.size(), 420u);
    ASSERT_EQ(s.robots.size(), 1u);
    const RobotSummary& robot = s.robots[0];
    EXPECT_GE(robot.length_m, 68.0);
    EXPECT_LE(robot.length_m, 295.0 * 1.02);
    const double rate = static_cast<double>(robot.inquiries) / robot.duration_s;
    EXPECT_GT(rate, 1.3);
    EXPECT_LT(rate, 1.45);
    const double speed = robot.length_m / robot.moving_time_s;
    EXPECT_GT(speed, 0.3);
    EXPECT_LT(speed, 0.5);
    // Dense tags: some to a few tens of tags per antenna pair and inquiry.
    for (const double tags : s.mean_tags_per_inquiry) {
      EXPECT_GT(tags, 5.0);
      EXPECT_LT(tags, 40.0);
    }
  }
}

TEST(SimulatorTest, SparseHasTheSameShapeWithFarFewerTags) {
  const SimulationResult dense = RunSim("supermarket", 2, {}, 50.0);
  const SimulationResult sparse = RunSim("sparse", 2, {}, 50.0);
  EXPECT_EQ(dense.dataset.layout, sparse.dataset.layout);
  EXPECT_LT(sparse.summary.tags * 3, dense.summary.tags);
  EXPECT_LT(sparse.summary.mean_tags_per_inquiry[0], dense.summary.mean_tags_per_inquiry[0]);
}

TEST(SimulatorTest, CorridorIsThePapersTrainingSet) {
  const SimulationResult r = RunSim("corridor", 1);
  EXPECT_EQ(r.summary.tags, 240u);
  ASSERT_EQ(r.summary.robots.size(), 1u);
  EXPECT_NEAR(r.summary.robots[0].length_m, 727.0, 727.0 * 0.03);
  EXPECT_GT(r.summary.inquiries, 9500u);
  EXPECT_LT(r.summary.inquiries, 11500u);
}

TEST(SimulatorTest, WarehouseRunsAFleetAmongThousandsOfTags) {
  const SimulationResult r = RunSim("warehouse", 1, {}, 80.0);
  EXPECT_EQ(r.summary.robots.size(), 3u);
  EXPECT_GE(r.summary.tags, 2000u);
  for (const RobotSummary& robot : r.summary.robots) EXPECT_NEAR(robot.length_m, 80.0, 2.0);
}

TEST(SimulatorTest, InquiriesAreInsideTheOdometryAndUseTwoAntennas) {
  const SimulationResult r = RunSim("sparse", 6, {}, 40.0);
  const io::Dataset& ds = r.dataset;
  EXPECT_EQ(ds.antenna_names, (std::vector<std::string>{"left", "right"}));
  const slam::Trajectory odom = ds.OdometryOf("r1");
  for (const slam::Inquiry& q : ds.inquiries) {
    ASSERT_EQ(q.fingerprint.num_antennas(), 2u);
    EXPECT_TRUE(odom.Covers(q.stamp_s));
  }
}

TEST(SimulatorTest, DatasetSurvivesAWriteAndReadBack) {
  const SimulationResult r = RunSim("supermarket", 8, 2, 30.0);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tagfleet_sim_test_" + std::to_string(::getpid()));
  ASSERT_TRUE(io::WriteDataset(r.dataset, dir).ok());
  StatusOr<io::Dataset> back = io::ReadDataset(dir);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(io::DatasetDifference(r.dataset, *back), "");
  std::filesystem::remove_all(dir);
}

TEST(SimulatorTest, BadOptionsAreRejectedWithTheirName) {
  SimulationOptions o;
  o.scenario = "mall";
  StatusOr<SimulationResult> r = Simulate(o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("mall"), std::string::npos);
  o.scenario = "supermarket";
  o.robots = 0;
  EXPECT_NE(ValidateOptions(o).message().find("--robots"), std::string::npos);
  o.robots.reset();
  o.length_m = -5.0;
  EXPECT_NE(ValidateOptions(o).message().find("--length"), std::string::npos);
}

TEST(SimulatorTest, SummaryNamesTheKeyNumbers) {
  const SimulationResult r = RunSim("sparse", 1, {}, 20.0);
  const std::string text = FormatSummary(r.summary);
  EXPECT_NE(text.find("1 robot(s)"), std::string::npos);
  EXPECT_NE(text.find("inquiries"), std::string::npos);
  EXPECT_NE(text.find("tags: 120"), std::string::npos);
  EXPECT_NE(text.find("left"), std::string::npos);
  EXPECT_NE(text.find("counts of detected tags: 1:"), std::string::npos);
  uint64_t entries = 0;
  for (const uint64_t n : r.summary.count_histogram) entries += n;
  uint64_t listed = 0;
  for (const auto& q : r.dataset.inquiries) {
    for (const auto& counts : q.fingerprint.antennas) listed += counts.size();
  }
  EXPECT_EQ(entries, listed);
}

}  // namespace
}  // namespace tagfleet::sim
