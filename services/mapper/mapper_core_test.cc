#include "services/mapper/mapper_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "io/pose_csv.h"
#include "method/dataset_runs.h"
#include "method/evaluation.h"
#include "services/mapper/data_dir.h"
#include "services/mapper/optimizer_loop.h"
#include "services/mapper/testing/feed.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"
#include "slam/eval/trajectory_evaluation.h"

namespace tagfleet::mapper {
namespace {

using testing::MakeSyntheticFleet;
using testing::SyntheticFleet;
using testing::SyntheticFleetOptions;
using testing::TempDir;

StatusOr<DataDirSetup> MakeSetup(const std::filesystem::path& dir, MapperConfig config = {}) {
  MapperOptions options;
  options.data_dir = (dir / "data").string();
  options.calibration_path = testing::WriteSyntheticCalibration(dir);
  options.config = config;
  return PrepareDataDir(options);
}

std::unique_ptr<MapperCore> Open(const DataDirSetup& setup) {
  CoreOptions options;
  options.sync_interval_s = 0.005;
  auto core = MapperCore::Open(setup, options);
  EXPECT_TRUE(core.ok()) << core.status().ToString();
  return core.ok() ? std::move(core).value() : nullptr;
}

// Offers messages [begin, end) of `order` and applies what is ready.
void Feed(MapperCore& core, const SyntheticFleet& fleet,
          const std::vector<const RobotMessage*>& order, size_t begin, size_t end) {
  testing::FeedRange(core, order, begin, end, fleet.tags);
}

// Robot by robot, each in seq order: every message is ready at once, but the graph is built in
// an order that differs from the stamp order evaluate uses.
void FeedRobotByRobot(MapperCore& core, const SyntheticFleet& fleet) {
  for (const auto& r : fleet.robots) {
    for (const auto& m : r.messages)
      ASSERT_EQ(testing::OfferAndApply(core, m, fleet.tags), OfferOutcome::kReady);
  }
}

std::map<std::string, std::vector<slam::StampedPose>> ByRobot(
    const std::vector<slam::StampedPose>& poses) {
  std::map<std::string, std::vector<slam::StampedPose>> out;
  for (const auto& p : poses) out[p.robot].push_back(p);
  return out;
}

// The largest distance between the export's and evaluate's pose of one inquiry; robots or
// pose counts that differ fail the test.
double WorstDistance(const std::vector<slam::StampedPose>& written,
                     const std::vector<slam::RobotTrajectory>& estimates) {
  std::map<std::string, const slam::Trajectory*> expected;
  for (const auto& r : estimates) expected[r.robot] = &r.trajectory;
  double worst = 0.0;
  for (const auto& [robot, poses] : ByRobot(written)) {
    if (!expected.count(robot)) {
      ADD_FAILURE() << robot << " is not in evaluate's result";
      return INFINITY;
    }
    const slam::Trajectory& e = *expected[robot];
    if (e.size() != poses.size()) {
      ADD_FAILURE() << robot << ": " << poses.size() << " poses, evaluate has " << e.size();
      return INFINITY;
    }
    for (size_t i = 0; i < poses.size(); ++i) {
      EXPECT_DOUBLE_EQ(e.stamps_s[i], poses[i].stamp_s);
      worst = std::max(worst, std::hypot(e.poses[i].x_m - poses[i].pose.x_m,
                                         e.poses[i].y_m - poses[i].pose.y_m));
    }
  }
  return worst;
}

class MapperCoreTest : public ::testing::Test {
 protected:
  MapperCoreTest() : dir_("mapper-core") {
    SyntheticFleetOptions o;
    o.robots = 3;
    o.duration_s = 75.0;
    fleet_ = MakeSyntheticFleet(o);
    order_ = fleet_.GlobalOrder();
  }
  TempDir dir_;
  SyntheticFleet fleet_;
  std::vector<const RobotMessage*> order_;
};

TEST_F(MapperCoreTest, IngestStoresMapsAndFindsSameAndCrossRobotClosures) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  Feed(*core, fleet_, order_, 0, order_.size());
  ASSERT_TRUE(core->Sync().ok());
  const CoreStats s = core->Stats();
  EXPECT_EQ(s.inquiries_applied, fleet_.inquiries());
  EXPECT_EQ(s.robots, 3u);
  EXPECT_EQ(s.nodes, fleet_.inquiries());
  EXPECT_EQ(s.pipeline_errors, 0u);
  EXPECT_EQ(s.store_errors, 0u);
  EXPECT_GT(s.loop_closures, 10u);
  EXPECT_EQ(s.frames, 1u) << "every robot joined the map frame through a cross-robot closure";
  for (const auto& r : fleet_.robots)
    EXPECT_EQ(core->DurableWatermark(r.name), r.messages.size()) << r.name;
}

// The rebuilt pipeline is the one `tagfleet evaluate` builds from the same data (same order,
// same options mapping), and the final optimisation gives the same trajectories.
TEST_F(MapperCoreTest, RestartRebuildsWhatEvaluateComputes) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  {
    auto core = Open(*setup);
    ASSERT_NE(core, nullptr);
    // Arrival order differs from stamp order (robot by robot): the replay order does not.
    ASSERT_NO_FATAL_FAILURE(FeedRobotByRobot(*core, fleet_));
    ASSERT_TRUE(core->Close().ok());
  }
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  EXPECT_EQ(core->recovery().inquiries, fleet_.inquiries());
  EXPECT_EQ(core->recovery().robots, 3u);
  EXPECT_EQ(core->recovery().nodes, fleet_.inquiries());

  const io::Dataset dataset = fleet_.ToDataset();
  auto evaluated = method::Evaluate(dataset, setup->calibration, setup->config.method);
  ASSERT_TRUE(evaluated.ok()) << evaluated.status().ToString();
  EXPECT_EQ(core->recovery().loop_closures, evaluated->closures.size());

  auto summary = core->FinalOptimize(std::nullopt);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  const std::filesystem::path csv = dir_.path() / "estimated.csv";
  ASSERT_TRUE(core->WriteEstimatedCsv(csv).ok());
  auto written = io::ReadPoseCsvFile(csv);
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  EXPECT_EQ(written->size(), fleet_.inquiries());

  // Node by node the same estimate as evaluate's.
  const double worst = WorstDistance(*written, evaluated->estimates);
  EXPECT_LT(worst, 1e-6) << "mapper export and tagfleet evaluate disagree";

  // And the joint error is far below odometry's.
  std::vector<slam::RobotTrajectory> truth;
  for (const auto& r : fleet_.robots) {
    slam::RobotTrajectory t{r.name, {}};
    for (const auto& p : r.truth) {
      t.trajectory.stamps_s.push_back(p.stamp_s);
      t.trajectory.poses.push_back(p.pose);
    }
    truth.push_back(std::move(t));
  }
  const auto scored = slam::EvaluateTrajectories(evaluated->estimates, truth);
  const auto odometry = slam::EvaluateTrajectories(evaluated->odometry, truth);
  EXPECT_LT(scored.joint.mean_m, 0.5 * odometry.pooled.mean_m)
      << "joint " << scored.joint.mean_m << " m, odometry " << odometry.pooled.mean_m << " m";
}

// A graph of places (docs/lifelong.md): fewer nodes than inquiries, still a pose per inquiry in
// the export and on the trajectory topic, and after a restart what evaluate computes with it.
TEST_F(MapperCoreTest, APlacesGraphRestartsToWhatEvaluateComputes) {
  MapperConfig config;
  config.method.graph = method::GraphKind::kPlaces;
  auto setup = MakeSetup(dir_.path(), config);
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  {
    auto core = Open(*setup);
    ASSERT_NE(core, nullptr);
    Feed(*core, fleet_, order_, 0, order_.size());
    const CoreStats s = core->Stats();
    EXPECT_LT(s.nodes, fleet_.inquiries() / 2);
    EXPECT_LE(s.index_documents, s.nodes);
    for (const transport::TrajectoryMsg& t : core->Trajectories(true, true, {})) {
      EXPECT_GT(t.nodes.stamps_s.size(), 100u) << t.robot << ": a pose per inquiry";
      EXPECT_EQ(t.nodes.stamps_s.back(), t.latest_stamp_s) << t.robot;
    }
    ASSERT_TRUE(core->Close().ok());
  }
  MapperOptions again;  // The recorded configuration.
  again.data_dir = (dir_.path() / "data").string();
  auto reopened = PrepareDataDir(again);
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  EXPECT_EQ(reopened->config.method.graph, method::GraphKind::kPlaces);
  auto core = Open(*reopened);
  ASSERT_NE(core, nullptr);
  EXPECT_LT(core->recovery().nodes, fleet_.inquiries() / 2);

  const io::Dataset dataset = fleet_.ToDataset();
  auto evaluated = method::Evaluate(dataset, setup->calibration, setup->config.method);
  ASSERT_TRUE(evaluated.ok()) << evaluated.status().ToString();
  EXPECT_EQ(evaluated->nodes, core->recovery().nodes);
  ASSERT_TRUE(core->FinalOptimize(std::nullopt).ok());
  const std::filesystem::path csv = dir_.path() / "estimated.csv";
  ASSERT_TRUE(core->WriteEstimatedCsv(csv).ok());
  auto written = io::ReadPoseCsvFile(csv);
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  EXPECT_EQ(written->size(), fleet_.inquiries());
  const double worst = WorstDistance(*written, evaluated->estimates);
  EXPECT_LT(worst, 1e-6) << "mapper export and tagfleet evaluate disagree";
  ASSERT_TRUE(evaluated->scores.has_ground_truth);
  EXPECT_LT(evaluated->scores.estimate.joint.mean_m,
            0.5 * evaluated->scores.odometry.pooled.mean_m);
}

// Without a restart: the live graph, built robot by robot (not in stamp order) and changed by a
// background round, is rebuilt at the final optimisation, which then gives evaluate's result.
TEST_F(MapperCoreTest, FinalOptimizeWithRebuildGivesWhatEvaluateComputes) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  ASSERT_NO_FATAL_FAILURE(FeedRobotByRobot(*core, fleet_));
  OptimizerLoop loop(*core, OptimizerLoopOptions{}, nullptr);
  ASSERT_TRUE(loop.RunRound());
  const uint64_t version = core->graph_version();

  auto summary = core->FinalOptimize(std::nullopt, /*rebuild=*/true);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_GT(core->graph_version(), version);
  EXPECT_EQ(core->Stats().nodes, fleet_.inquiries()) << "the rebuild holds every inquiry once";
  const std::filesystem::path csv = dir_.path() / "estimated.csv";
  ASSERT_TRUE(core->WriteEstimatedCsv(csv).ok());
  auto written = io::ReadPoseCsvFile(csv);
  ASSERT_TRUE(written.ok()) << written.status().ToString();
  ASSERT_EQ(written->size(), fleet_.inquiries());

  auto evaluated = method::Evaluate(fleet_.ToDataset(), setup->calibration, setup->config.method);
  ASSERT_TRUE(evaluated.ok()) << evaluated.status().ToString();
  const double worst = WorstDistance(*written, evaluated->estimates);
  EXPECT_LT(worst, 1e-6) << "the mapper's final result and tagfleet evaluate disagree";
  EXPECT_EQ(core->Stats().closures_dropped, evaluated->guard.dropped.size())
      << "the final solve's closure guard drops what evaluate's drops";
}

// The service's mode: nodes (and so latest poses) at once, detection later in idle time. The
// loop closures must be those of inline detection for the same arrival order, and a restart
// replays inline.
TEST_F(MapperCoreTest, DeferredDetectionFindsWhatInlineDetectionFinds) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  TempDir other("mapper-core-deferred");
  auto deferred_setup = MakeSetup(other.path());
  ASSERT_TRUE(deferred_setup.ok()) << deferred_setup.status().ToString();
  auto inline_core = Open(*setup);
  ASSERT_NE(inline_core, nullptr);
  CoreOptions options;
  options.sync_interval_s = 0.005;
  options.defer_detection = true;
  auto opened = MapperCore::Open(*deferred_setup, options);
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  std::unique_ptr<MapperCore> core = std::move(opened).value();

  // Robot by robot: each robot's whole drive is ready at once, so the queue gets long.
  ASSERT_NO_FATAL_FAILURE(FeedRobotByRobot(*inline_core, fleet_));
  const size_t half = fleet_.robots.size() / 2;
  for (size_t r = 0; r < fleet_.robots.size(); ++r) {
    for (const auto& m : fleet_.robots[r].messages)
      ASSERT_EQ(testing::OfferAndApply(*core, m, fleet_.tags), OfferOutcome::kReady);
    if (r + 1 == half) {
      // Part of the queue worked off in between, as the ingest thread does when input pauses.
      const size_t pending = core->pending_detections();
      ASSERT_GT(pending, 10u);
      for (size_t i = 0; i < pending / 2; ++i) core->DetectNext();
      EXPECT_EQ(core->pending_detections(), pending - pending / 2);
    }
  }
  CoreStats s = core->Stats();
  EXPECT_EQ(s.nodes, fleet_.inquiries()) << "every node is there before its detection";
  EXPECT_GT(s.pending_detections, 0u);
  EXPECT_LT(s.loop_closures, inline_core->Stats().loop_closures);
  EXPECT_EQ(core->Trajectories(false, /*own_frames=*/true).size(), fleet_.robots.size());
  const uint64_t counter = core->change_counter();
  size_t left = core->pending_detections();
  while (left > 0) {
    const size_t now = core->DetectNext();
    ASSERT_EQ(now, left - 1);
    left = now;
  }
  EXPECT_EQ(core->DetectNext(), 0u) << "nothing left to run";
  EXPECT_GT(core->change_counter(), counter) << "closure edges wake the optimiser";
  s = core->Stats();
  EXPECT_EQ(s.pending_detections, 0u);
  EXPECT_EQ(s.pipeline_errors, 0u);
  EXPECT_EQ(s.frames, inline_core->Stats().frames);

  const auto want = inline_core->LoopClosures();
  const auto got = core->LoopClosures();
  EXPECT_GT(want.size(), 10u);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].query, want[i].query) << i;
    EXPECT_EQ(got[i].match, want[i].match) << i;
    EXPECT_EQ(got[i].similarity, want[i].similarity) << i;
  }

  // A restart replays the store with inline detection (the same order for both stores), and
  // deferral applies to what arrives afterwards only.
  ASSERT_TRUE(inline_core->Close().ok());
  ASSERT_TRUE(core->Close().ok());
  inline_core.reset();
  core.reset();
  auto inline_again = Open(*setup);
  ASSERT_NE(inline_again, nullptr);
  auto reopened = MapperCore::Open(*deferred_setup, options);
  ASSERT_TRUE(reopened.ok()) << reopened.status().ToString();
  EXPECT_EQ((*reopened)->pending_detections(), 0u);
  EXPECT_EQ((*reopened)->recovery().loop_closures, inline_again->recovery().loop_closures);
  EXPECT_EQ((*reopened)->recovery().nodes, fleet_.inquiries());
}

TEST_F(MapperCoreTest, FinalOptimizeRunsDeferredDetections) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  CoreOptions options;
  options.sync_interval_s = 0.005;
  options.defer_detection = true;
  auto core = MapperCore::Open(*setup, options);
  ASSERT_TRUE(core.ok()) << core.status().ToString();
  Feed(**core, fleet_, order_, 0, order_.size());
  ASSERT_GT((*core)->pending_detections(), 0u);
  ASSERT_TRUE((*core)->FinalOptimize(std::nullopt).ok());
  EXPECT_EQ((*core)->pending_detections(), 0u);
  EXPECT_GT((*core)->Stats().loop_closures, 10u);
}

TEST_F(MapperCoreTest, RestartContinuesAfterTheWatermark) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok());
  const size_t half = order_.size() / 2;
  std::map<std::string, uint64_t> acked;
  {
    auto core = Open(*setup);
    ASSERT_NE(core, nullptr);
    Feed(*core, fleet_, order_, 0, half);
    ASSERT_TRUE(core->Sync().ok());
    for (const auto& w : core->DurableWatermarks()) acked[w.robot] = w.seq;
    // Destroyed without a final optimisation, as after a crash once the data are synced.
  }
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  for (const auto& [robot, w] : acked) {
    EXPECT_EQ(core->DurableWatermark(robot), w) << "acknowledged data lost for " << robot;
    EXPECT_EQ(core->sequencer().next_expected(robot), w + 1);
  }
  // The agents resend from their watermark; a few older ones too.
  size_t duplicates = 0;
  for (size_t i = 0; i < order_.size(); ++i) {
    if (testing::OfferAndApply(*core, *order_[i], fleet_.tags) == OfferOutcome::kDuplicate)
      ++duplicates;
  }
  EXPECT_EQ(duplicates, half);
  const CoreStats s = core->Stats();
  EXPECT_EQ(s.nodes, fleet_.inquiries()) << "every inquiry once";
  EXPECT_EQ(s.pipeline_errors, 0u);
  ASSERT_TRUE(core->Sync().ok());
  for (const auto& r : fleet_.robots) EXPECT_EQ(core->DurableWatermark(r.name), r.messages.size());
}

TEST_F(MapperCoreTest, StartPosesPutEveryRobotInTheMapFrameFromItsFirstNode) {
  MapperConfig config;
  for (const auto& r : fleet_.robots) config.start_poses.push_back({r.name, r.start_pose});
  auto setup = MakeSetup(dir_.path(), config);
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  // A few steps only: no closure yet.
  Feed(*core, fleet_, order_, 0, 60);
  EXPECT_EQ(core->Stats().loop_closures, 0u);
  EXPECT_EQ(core->Stats().frames, 3u);
  const auto trajectories = core->Trajectories(true, /*own_frames=*/false);
  ASSERT_EQ(trajectories.size(), 3u) << "all robots in the map frame";
  for (const auto& t : trajectories) {
    const auto& robot = *std::find_if(fleet_.robots.begin(), fleet_.robots.end(),
                                      [&](const auto& r) { return r.name == t.robot; });
    ASSERT_FALSE(t.nodes.empty());
    // The first node is at the first inquiry, at the stamp of the first odometry sample.
    EXPECT_NEAR(t.nodes.poses[0].x_m, robot.start_pose.x_m, 1e-6);
    EXPECT_NEAR(t.nodes.poses[0].y_m, robot.start_pose.y_m, 1e-6);
  }
  // Without start poses only the first robot's frame is the map frame.
  TempDir other("mapper-core-noprior");
  auto plain = MakeSetup(other.path());
  ASSERT_TRUE(plain.ok());
  auto core2 = Open(*plain);
  Feed(*core2, fleet_, order_, 0, 60);
  EXPECT_EQ(core2->Trajectories(false, false).size(), 1u);
  EXPECT_EQ(core2->Trajectories(false, true).size(), 3u);
}

TEST_F(MapperCoreTest, SolutionFromBeforeAMergeIsDiscarded) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok());
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  size_t i = 0;
  // Feed until two robots are in separate frames, and copy the graph then.
  while (i < order_.size() && core->Stats().robots < 3) Feed(*core, fleet_, order_, i, i + 1), ++i;
  ASSERT_GT(core->Stats().frames, 1u);
  MapperCore::GraphCopy copy = core->CopyGraph();
  const size_t frames = core->Stats().frames;
  while (i < order_.size() && core->Stats().frames == frames)
    Feed(*core, fleet_, order_, i, i + 1), ++i;
  ASSERT_LT(core->Stats().frames, frames) << "no merge happened";
  const uint64_t version = core->graph_version();
  EXPECT_FALSE(core->ApplySolution(copy.graph, copy.graph.Estimates()));
  EXPECT_EQ(core->graph_version(), version);
  // A copy taken after the merge applies, nodes added since are chained on.
  copy = core->CopyGraph();
  Feed(*core, fleet_, order_, i, std::min(order_.size(), i + 20));
  EXPECT_TRUE(core->ApplySolution(copy.graph, copy.graph.Estimates()));
  EXPECT_EQ(core->graph_version(), version + 1);
}

// The optimiser keeps one copy and catches it up each round; it must equal a fresh copy, also
// after write-backs changed old estimates, and be copied whole after the pipeline is rebuilt.
TEST_F(MapperCoreTest, UpdatedCopyEqualsAFreshCopy) {
  auto setup = MakeSetup(dir_.path());
  ASSERT_TRUE(setup.ok());
  auto core = Open(*setup);
  ASSERT_NE(core, nullptr);
  auto expect_equal = [](const slam::PoseGraph& a, const slam::PoseGraph& b) {
    ASSERT_EQ(a.num_nodes(), b.num_nodes());
    ASSERT_EQ(a.num_edges(), b.num_edges());
    EXPECT_EQ(a.NumComponents(), b.NumComponents());
    for (size_t i = 0; i < a.num_nodes(); ++i) {
      EXPECT_EQ(a.node(i).key, b.node(i).key);
      EXPECT_EQ(a.node(i).estimate.x_m, b.node(i).estimate.x_m) << i;
      EXPECT_EQ(a.node(i).estimate.theta_rad, b.node(i).estimate.theta_rad) << i;
      EXPECT_EQ(a.EdgesOf(i), b.EdgesOf(i)) << i;
      EXPECT_EQ(a.ComponentOf(i), b.ComponentOf(i)) << i;
    }
  };
  MapperCore::GraphCopy copy;
  const size_t step = order_.size() / 4;
  for (size_t begin = 0; begin < order_.size(); begin += step) {
    Feed(*core, fleet_, order_, begin, std::min(order_.size(), begin + step));
    core->UpdateCopy(copy);
    const MapperCore::GraphCopy fresh = core->CopyGraph();
    ASSERT_NO_FATAL_FAILURE(expect_equal(copy.graph, fresh.graph));
    EXPECT_EQ(copy.change_counter, fresh.change_counter);
    // A write-back moves old nodes; the next catch-up must take that over.
    std::vector<slam::Pose2> moved = copy.graph.Estimates();
    for (slam::Pose2& p : moved) p.x_m += 0.25;
    ASSERT_TRUE(core->ApplySolution(copy.graph, moved));
  }
  core->UpdateCopy(copy);
  ASSERT_NO_FATAL_FAILURE(expect_equal(copy.graph, core->CopyGraph().graph));

  // The rebuild replaces the graph with one of the same nodes in another order.
  ASSERT_TRUE(core->FinalOptimize(std::nullopt, /*rebuild=*/true).ok());
  const uint64_t generation = copy.pipeline_generation;
  core->UpdateCopy(copy);
  EXPECT_NE(copy.pipeline_generation, generation);
  ASSERT_NO_FATAL_FAILURE(expect_equal(copy.graph, core->CopyGraph().graph));
}

// A data directory first started with --method paper restarts, with or without the flag: what the
// variant implies is not stored apart from it.
TEST(MapperDataDirTest, APaperMethodDirectoryRestarts) {
  TempDir dir("mapper-datadir-paper");
  MapperOptions first;
  first.data_dir = (dir.path() / "data").string();
  first.calibration_path = testing::WriteSyntheticCalibration(dir.path());
  first.config.method.variant = method::MethodVariant::kPaper;
  first.given = {"method"};
  method::ApplyVariantDefaults(first.config.method, first.given);
  auto created = PrepareDataDir(first);
  ASSERT_TRUE(created.ok()) << created.status().ToString();
  EXPECT_EQ(method::EffectiveClosureSelection(created->config.method),
            method::ClosureSelection::kNone);

  MapperOptions again;  // Nothing given: the recorded configuration.
  again.data_dir = first.data_dir;
  auto restarted = PrepareDataDir(again);
  ASSERT_TRUE(restarted.ok()) << restarted.status().ToString();
  EXPECT_EQ(restarted->config.method.variant, method::MethodVariant::kPaper);
  EXPECT_EQ(method::EffectiveClosureSelection(restarted->config.method),
            method::ClosureSelection::kNone);
  auto pipeline = MakePipeline(restarted->config, restarted->calibration);
  EXPECT_TRUE(pipeline.ok()) << pipeline.status().ToString();
}

TEST(MapperDataDirTest, RestartWithDifferentOptionsIsRefusedUnlessForced) {
  TempDir dir("mapper-datadir");
  MapperOptions first;
  first.data_dir = (dir.path() / "data").string();
  ASSERT_FALSE(PrepareDataDir(first).ok()) << "a new directory needs --calibration";
  first.calibration_path = testing::WriteSyntheticCalibration(dir.path());
  ASSERT_TRUE(PrepareDataDir(first).ok());

  MapperOptions again;  // Nothing given: the recorded configuration.
  again.data_dir = first.data_dir;
  again.config.method.theta_s = 0.9;  // Not given on the command line: ignored.
  auto setup = PrepareDataDir(again);
  ASSERT_TRUE(setup.ok()) << setup.status().ToString();
  EXPECT_EQ(setup->config.method.theta_s, first.config.method.theta_s);

  again.given = {"theta_s"};
  auto refused = PrepareDataDir(again);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(refused.status().message().find("theta_s"), std::string::npos);
  EXPECT_NE(refused.status().message().find("--force"), std::string::npos);

  again.force = true;
  auto forced = PrepareDataDir(again);
  ASSERT_TRUE(forced.ok()) << forced.status().ToString();
  EXPECT_EQ(forced->config.method.theta_s, 0.9);
  auto loaded = LoadDataDir(first.data_dir);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->config.method.theta_s, 0.9) << "the record follows a forced change";

  // A different calibration file is a difference too.
  MapperOptions calib = again;
  calib.force = false;
  calib.given.clear();
  io::CalibrationSet other = testing::SyntheticCalibration();
  other.min_inquiries_per_m = 4.0;
  const auto other_path = dir.path() / "other.tfcal";
  ASSERT_TRUE(io::WriteCalibrationFile(other, other_path).ok());
  calib.calibration_path = other_path.string();
  auto refused_calibration = PrepareDataDir(calib);
  ASSERT_FALSE(refused_calibration.ok());
  EXPECT_NE(refused_calibration.status().message().find("calibration"), std::string::npos);
}

TEST(MapperConfigTest, JsonRoundTripAndStartPoseParsing) {
  MapperConfig c;
  c.method.measure = slam::SimilarityMeasure::kTerm;
  c.method.theta_s = 0.31;
  c.antennas = {"a1", "a2", "a3"};
  c.start_poses = {{"r1", slam::Pose2(1.5, -2, 0.25)}};
  auto back = MapperConfigFromJson(MapperConfigToJson(c), "mapper.json");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_TRUE(ConfigDifferences(c, *back).empty());
  auto p = ParseStartPose("dock-3=1,2.5,-0.5");
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->robot, "dock-3");
  EXPECT_EQ(p->pose.y_m, 2.5);
  EXPECT_EQ(p->pose.theta_rad, -0.5);
  for (const char* bad :
       {"r1", "r1=1,2", "r1=1,2,x", "=1,2,3", "r 1=1,2,3", "r1=1,2,3,4", "r1=nan,0,0"})
    EXPECT_FALSE(ParseStartPose(bad).ok()) << bad;
  MapperConfig dup;
  dup.antennas = {"left", "left"};
  EXPECT_FALSE(dup.Validate().ok());
}

// Numbers out of a field's range or of the wrong JSON type are refused, not converted (a double
// of 1e300 converted to int is undefined behaviour).
TEST(MapperConfigTest, JsonNumbersOutOfRangeOrOfTheWrongTypeAreRefused) {
  const std::string good = MapperConfigToJson(MapperConfig{});
  ASSERT_TRUE(MapperConfigFromJson(good, "mapper.json").ok());
  auto replaced = [&](const std::string& key, const std::string& value) {
    nlohmann::json j = nlohmann::json::parse(good);
    j[key] = nlohmann::json::parse(value);
    return j.dump();
  };
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"format_version", "1e300"},
                                                        {"format_version", "1.5"},
                                                        {"format_version", "\"1\""},
                                                        {"format_version", "99999999999"},
                                                        {"max_iterations", "1e300"},
                                                        {"max_iterations", "-99999999999"},
                                                        {"theta_s", "\"x\""}}) {
    auto bad = MapperConfigFromJson(replaced(key, value), "mapper.json");
    ASSERT_FALSE(bad.ok()) << key << " = " << value;
    EXPECT_NE(bad.status().message().find(key), std::string::npos) << bad.status().message();
  }
  EXPECT_FALSE(MapperConfigFromJson(std::string(2 << 20, '['), "mapper.json").ok());
}

}  // namespace
}  // namespace tagfleet::mapper
