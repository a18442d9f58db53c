#include "agents/robot/dataset_source.h"

#include <gtest/gtest.h>

#include <set>

#include "agents/robot/source_spec.h"
#include "io/dataset_test_util.h"
#include "sim/simulator.h"

namespace tagfleet::agent {
namespace {

io::Dataset TwoRobots() {
  io::Dataset d;
  d.antenna_names = {"left", "right"};
  for (int i = 0; i <= 4; ++i) {
    d.odometry.push_back({"a", 0.1 * i, slam::Pose2(i, 0, 0)});
    d.odometry.push_back({"b", 0.1 * i + 0.03, slam::Pose2(0, i, 0)});
  }
  auto inquiry = [](const std::string& robot, double t) {
    return slam::Inquiry{robot, t, slam::Fingerprint{{{}, {}}}};
  };
  d.inquiries = {inquiry("a", 0.05), inquiry("b", 0.2), inquiry("a", 0.1), inquiry("a", 0.35)};
  return d;
}

TEST(DatasetSourceTest, OdometryCoveringAnInquiryGoesFirst) {
  auto source = DatasetSource::Create(TwoRobots(), "a", "test");
  ASSERT_TRUE(source.ok()) << source.status().ToString();
  const std::vector<AgentEvent>& ev = (*source)->events();
  // odo 0, odo .1, inq .05, inq .1 (equal stamp: covered), odo .2, odo .3, odo .4, inq .35
  ASSERT_EQ(ev.size(), 8u);
  const std::vector<bool> kinds = {false, false, true, true, false, false, false, true};
  const std::vector<double> stamps = {0.0, 0.1, 0.05, 0.1, 0.2, 0.30000000000000004, 0.4, 0.35};
  const std::vector<double> releases = {0.0, 0.1, 0.1, 0.1, 0.2, 0.30000000000000004, 0.4, 0.4};
  for (size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev[i].is_inquiry(), kinds[i]) << i;
    EXPECT_DOUBLE_EQ(ev[i].stamp_s(), stamps[i]) << i;
    EXPECT_DOUBLE_EQ(ev[i].release_s, releases[i]) << i;
  }
  EXPECT_EQ((*source)->total_odometry(), 5u);
  EXPECT_EQ((*source)->total_inquiries(), 3u);
  EXPECT_EQ((*source)->antenna_names(), (std::vector<std::string>{"left", "right"}));
}

TEST(DatasetSourceTest, ReleaseTimesNeverDecrease) {
  auto source = DatasetSource::Create(TwoRobots(), "b", "test");
  ASSERT_TRUE(source.ok());
  double last = -1.0;
  size_t n = 0;
  while (const AgentEvent* e = (*source)->Peek()) {
    EXPECT_GE(e->release_s, last);
    last = e->release_s;
    (*source)->Pop();
    ++n;
  }
  EXPECT_EQ(n, 6u);
  EXPECT_EQ((*source)->Peek(), nullptr);
}

TEST(DatasetSourceTest, UnknownRobotListsTheDatasetsRobots) {
  auto source = DatasetSource::Create(TwoRobots(), "c", "test");
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().code(), StatusCode::kNotFound);
  EXPECT_NE(source.status().message().find("robots: a, b"), std::string::npos)
      << source.status().message();
}

TEST(SimSourceTest, SimulatedRobotMatchesTheFleetSimulation) {
  auto one = OpenSimSource("corridor", 3, "r1");
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  EXPECT_GT((*one)->total_inquiries(), 10u);
  EXPECT_GT((*one)->total_odometry(), (*one)->total_inquiries());
  auto bad = OpenSimSource("corridor", 3, "robot7");
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
}

TEST(SourceSpecTest, ParsesBothForms) {
  auto sim = ParseSourceSpec("sim:warehouse:42");
  ASSERT_TRUE(sim.ok());
  EXPECT_EQ(sim->kind, SourceSpec::Kind::kSim);
  EXPECT_EQ(sim->scenario, "warehouse");
  EXPECT_EQ(sim->seed, 42u);
  auto sim_default = ParseSourceSpec("sim:corridor");
  ASSERT_TRUE(sim_default.ok());
  EXPECT_EQ(sim_default->seed, 1u);
  auto replay = ParseSourceSpec("replay:out/ds");
  ASSERT_TRUE(replay.ok());
  EXPECT_EQ(replay->kind, SourceSpec::Kind::kReplay);
  EXPECT_EQ(replay->dataset, "out/ds");
}

TEST(SourceSpecTest, RejectsBadSpecsWithAMessage) {
  for (const char* bad : {"", "warehouse", "sim:", "sim:mall", "sim:warehouse:", "sim:warehouse:x",
                          "sim:warehouse:-1", "replay:"}) {
    auto spec = ParseSourceSpec(bad);
    EXPECT_FALSE(spec.ok()) << bad;
    EXPECT_EQ(spec.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(spec.status().message().find("--source"), std::string::npos) << bad;
  }
}

TEST(ReplaySourceTest, MissingFolderIsNotFound) {
  auto source = OpenReplaySource("/nonexistent/tagfleet-dataset", "r1");
  EXPECT_EQ(source.status().code(), StatusCode::kNotFound) << source.status().ToString();
}

// A simulated folder whose inventory changes (tag_changes.csv) replays like any other: the
// robot's inquiries in order, each read naming the EPC the simulator read, appeared tags too.
TEST(ReplaySourceTest, DatasetWithTagChangesReplays) {
  sim::SimulationOptions o;
  o.scenario = "warehouse";
  o.seed = 4;
  o.robots = 2;
  o.length_m = 60.0;
  o.inventory_changes = {1.0, 0.5, 0.5, 1};
  StatusOr<sim::SimulationResult> simulated = sim::Simulate(o);
  ASSERT_TRUE(simulated.ok()) << simulated.status().ToString();
  const io::Dataset& truth = simulated->dataset;
  ASSERT_FALSE(truth.tag_changes.empty());
  io::testing::ScopedTempDir dir;
  ASSERT_TRUE(io::WriteDataset(truth, dir.path()).ok());
  ASSERT_TRUE(std::filesystem::exists(dir.path() / io::kTagChangesFile));

  auto source = OpenReplaySource(dir.path(), "r2");
  ASSERT_TRUE(source.ok()) << source.status().ToString();
  const std::vector<const slam::Inquiry*> expected = truth.InquiriesOf("r2");
  EXPECT_EQ((*source)->total_inquiries(), expected.size());
  std::set<slam::Epc> appeared;
  for (const auto& c : truth.tag_changes) {
    if (c.kind == slam::TagChangeKind::kAppeared) appeared.insert(c.epc);
  }
  size_t q = 0, appeared_reads = 0;
  for (; const AgentEvent* e = (*source)->Peek(); (*source)->Pop()) {
    if (!e->is_inquiry()) continue;
    ASSERT_LT(q, expected.size());
    const slam::Inquiry& got = std::get<InquiryEvent>(e->payload).inquiry;
    const slam::Inquiry& want = *expected[q++];
    EXPECT_EQ(got.stamp_s, want.stamp_s);
    ASSERT_EQ(got.fingerprint.antennas.size(), want.fingerprint.antennas.size());
    for (size_t a = 0; a < got.fingerprint.antennas.size(); ++a) {
      std::set<std::pair<slam::Epc, uint32_t>> g, w;
      for (const auto& c : got.fingerprint.antennas[a]) {
        g.insert({(*source)->dictionary().epc(c.tag), c.count});
        if (appeared.contains((*source)->dictionary().epc(c.tag))) ++appeared_reads;
      }
      for (const auto& c : want.fingerprint.antennas[a]) w.insert({truth.tags.epc(c.tag), c.count});
      EXPECT_EQ(g, w) << "inquiry at t " << want.stamp_s;
    }
  }
  EXPECT_EQ(q, expected.size());
  EXPECT_GT(appeared_reads, 0u);
}

}  // namespace
}  // namespace tagfleet::agent
