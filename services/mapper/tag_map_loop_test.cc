#include "services/mapper/tag_map_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>

#include "io/calibration_file.h"
#include "io/tag_map_csv.h"
#include "method/tag_mapping.h"
#include "services/mapper/data_dir.h"
#include "services/mapper/optimizer_loop.h"
#include "services/mapper/testing/feed.h"
#include "services/mapper/testing/synthetic_fleet.h"
#include "services/mapper/testing/test_dirs.h"

namespace tagfleet::mapper {
namespace {

using testing::MakeSyntheticFleet;
using testing::SyntheticFleet;
using testing::SyntheticFleetOptions;
using testing::TempDir;

class TagMapLoopTest : public ::testing::Test {
 protected:
  TagMapLoopTest() : dir_("tag-map-loop") {
    SyntheticFleetOptions o;
    o.robots = 2;
    o.duration_s = 40.0;
    fleet_ = MakeSyntheticFleet(o);
    order_ = fleet_.GlobalOrder();
    for (const io::TagTruth& t : fleet_.tag_truth) truth_[t.epc] = t;
  }

  // A data dir whose calibration carries a detection model learned from the fleet itself, with
  // the start poses of the first `with_start_pose` robots (all by default), which are in the
  // (true) map frame from the start.
  std::unique_ptr<MapperCore> OpenCore(size_t with_start_pose = SIZE_MAX) {
    io::CalibrationSet calibration = testing::SyntheticCalibration();
    auto model = method::TrainDetectionModel(fleet_.ToDataset());
    EXPECT_TRUE(model.ok()) << model.status().ToString();
    if (!model.ok()) return nullptr;
    calibration.detection_model = *model;
    const std::filesystem::path cal = dir_.path() / "with-model.tfcal";
    EXPECT_TRUE(io::WriteCalibrationFile(calibration, cal).ok());
    MapperOptions options;
    options.data_dir = (dir_.path() / "data").string();
    options.calibration_path = cal.string();
    for (size_t r = 0; r < fleet_.robots.size() && r < with_start_pose; ++r)
      options.config.start_poses.push_back({fleet_.robots[r].name, fleet_.robots[r].start_pose});
    auto setup = PrepareDataDir(options);
    EXPECT_TRUE(setup.ok()) << setup.status().ToString();
    if (!setup.ok()) return nullptr;
    CoreOptions core_options;
    core_options.sync_interval_s = 0.005;
    auto core = MapperCore::Open(*setup, core_options);
    EXPECT_TRUE(core.ok()) << core.status().ToString();
    return core.ok() ? std::move(core).value() : nullptr;
  }

  void Feed(MapperCore& core, size_t begin, size_t end) {
    testing::FeedRange(core, order_, begin, end, fleet_.tags);
  }

  TempDir dir_;
  SyntheticFleet fleet_;
  std::vector<const RobotMessage*> order_;
  std::map<slam::Epc, io::TagTruth> truth_;
};

TEST_F(TagMapLoopTest, PublishesEveryMappedTagThenOnlyWhatChanged) {
  std::unique_ptr<MapperCore> core = OpenCore();
  ASSERT_NE(core, nullptr);
  std::map<slam::Epc, transport::TagMapEntryMsg> published;
  size_t publish_calls = 0;
  size_t change_calls = 0;
  TagMapLoop loop(
      *core, core->setup().calibration.detection_model, {},
      [&](const std::vector<transport::TagMapEntryMsg>& entries) {
        ++publish_calls;
        for (const auto& e : entries) published[e.epc] = e;
      },
      [&](const std::vector<transport::TagChangeMsg>& changes) {
        ++change_calls;
        return changes.size();
      });

  // Nothing stored yet: nothing to publish.
  EXPECT_EQ(loop.RunRound(), 0u);
  EXPECT_EQ(publish_calls, 0u);

  Feed(*core, 0, order_.size() / 2);
  const size_t first = loop.RunRound();
  ASSERT_GT(first, 0u);
  EXPECT_EQ(published.size(), first);
  EXPECT_EQ(loop.Entries().size(), first);

  // Nothing new: nothing recomputed, nothing sent.
  EXPECT_EQ(loop.RunRound(), 0u);
  EXPECT_EQ(publish_calls, 1u);

  // The second half and an optimisation: tags near the new or moved inquiries.
  Feed(*core, order_.size() / 2, order_.size());
  OptimizerLoop optimizer(*core, {}, nullptr);
  ASSERT_TRUE(optimizer.RunRound());
  const size_t second = loop.RunRound();
  EXPECT_GT(second, 0u);
  const std::vector<transport::TagMapEntryMsg> all = loop.Entries();
  EXPECT_EQ(published.size(), all.size());
  const TagMapLoopStats stats = loop.stats();
  EXPECT_EQ(stats.tags, all.size());
  EXPECT_EQ(stats.rounds, 4u);
  EXPECT_EQ(stats.entries_published, first + second);
  // The map's change log stays empty without change detection: no change is offered.
  EXPECT_EQ(change_calls, 0u);
  EXPECT_EQ(stats.changes_published, 0u);
  EXPECT_EQ(stats.last_change_seq, 0u);
  EXPECT_EQ(stats.inquiries, fleet_.inquiries());

  // What was published is the current map, entry for entry; it equals the batch pass over the
  // current trajectories (up to the moves below TagMapOptions' thresholds that left tags as they
  // were), and lies near the truth (the robots start at their true poses, so the map frame is
  // the truth's).
  std::map<std::string, slam::Trajectory> trajectories;
  for (const transport::TrajectoryMsg& t : core->Trajectories(true, false))
    trajectories[t.robot] = t.nodes;
  ASSERT_EQ(trajectories.size(), 2u);
  auto batch =
      method::MapTags(fleet_.ToDataset(), trajectories, core->setup().calibration.detection_model);
  ASSERT_TRUE(batch.ok()) << batch.status().ToString();
  ASSERT_EQ(batch->size(), all.size());
  std::vector<double> errors;
  double worst_vs_batch = 0.0;
  for (size_t i = 0; i < all.size(); ++i) {
    const transport::TagMapEntryMsg& e = all[i];
    ASSERT_TRUE(published.count(e.epc)) << e.epc.ToString();
    EXPECT_EQ(published[e.epc], e) << e.epc.ToString();
    ASSERT_TRUE(truth_.count(e.epc)) << e.epc.ToString();
    EXPECT_TRUE(std::isfinite(e.x_m) && std::isfinite(e.y_m));
    EXPECT_GT(e.cov_xx_m2, 0.0);
    EXPECT_GT(e.cov_yy_m2, 0.0);
    EXPECT_GE(e.n_reads, 1u);
    EXPECT_TRUE(e.last_robot == "r1" || e.last_robot == "r2") << e.last_robot;
    const io::TagMapRow& b = (*batch)[i];
    ASSERT_EQ(b.epc, e.epc);
    EXPECT_EQ(b.n_reads, e.n_reads);
    worst_vs_batch = std::max(worst_vs_batch, std::hypot(b.x_m - e.x_m, b.y_m - e.y_m));
    errors.push_back(std::hypot(e.x_m - truth_[e.epc].x_m, e.y_m - truth_[e.epc].y_m));
  }
  EXPECT_LT(worst_vs_batch, 0.2) << "incremental vs batch pass";
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 1.0) << "median tag error";

  // tags_estimated.csv holds the same entries.
  const std::filesystem::path csv = dir_.path() / "tags.csv";
  ASSERT_TRUE(loop.WriteCsv(csv).ok());
  std::ifstream in(csv);
  std::string line;
  size_t rows = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state");
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, all.size());
  // The published state is the one the CSV's state column holds, tag for tag.
  auto read = io::ReadTagMapCsv(csv);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  for (const io::TagMapRow& r : *read) {
    ASSERT_TRUE(published.count(r.epc)) << r.epc.ToString();
    EXPECT_EQ(published[r.epc].state, r.state) << r.epc.ToString();
  }
  ASSERT_TRUE(core->Close().ok());
}

// The published state is the mapping pass's (slam::StateOf): this fleet's drive places every tag
// with the default bounds; asking for more independent places than any tag has makes each one
// unplaced, with its estimate still published.
TEST_F(TagMapLoopTest, PublishedEntriesCarryTheStateOfTheMappingPass) {
  for (const bool demanding : {false, true}) {
    SCOPED_TRACE(demanding ? "unplaced_min_places 1e6" : "default bounds");
    std::unique_ptr<MapperCore> core = OpenCore();
    ASSERT_NE(core, nullptr);
    Feed(*core, 0, order_.size());
    TagMapLoopOptions options;
    if (demanding) options.map.posterior.unplaced_min_places = 1e6;
    std::vector<transport::TagMapEntryMsg> published;
    TagMapLoop loop(*core, core->setup().calibration.detection_model, options,
                    [&](const std::vector<transport::TagMapEntryMsg>& e) {
                      published.insert(published.end(), e.begin(), e.end());
                    });
    ASSERT_GT(loop.RunRound(), 0u);
    ASSERT_FALSE(published.empty());
    const slam::TagState want = demanding ? slam::TagState::kUnplaced : slam::TagState::kPresent;
    for (const transport::TagMapEntryMsg& e : published) {
      EXPECT_EQ(e.state, want) << e.epc.ToString();
      EXPECT_TRUE(std::isfinite(e.x_m) && std::isfinite(e.y_m));
    }
    ASSERT_TRUE(core->Close().ok());
    std::filesystem::remove_all(dir_.path() / "data");
  }
}

TEST_F(TagMapLoopTest, ARobotOutsideTheMapFrameIsLeftOutUntilItJoins) {
  // Only r1 has a start pose: r2's frame is its own until a cross-robot closure joins it.
  std::unique_ptr<MapperCore> core = OpenCore(1);
  ASSERT_NE(core, nullptr);
  // r2's messages only: r2 never meets r1, so nothing is in the map frame.
  for (const auto& m : fleet_.robots[1].messages)
    ASSERT_EQ(testing::OfferAndApply(*core, m, fleet_.tags), OfferOutcome::kReady);
  size_t sent = 0;
  TagMapLoop loop(*core, core->setup().calibration.detection_model, {},
                  [&](const std::vector<transport::TagMapEntryMsg>& e) { sent += e.size(); });
  EXPECT_EQ(loop.RunRound(), 0u);
  EXPECT_EQ(sent, 0u);
  EXPECT_EQ(loop.stats().inquiries, 0u);
  ASSERT_TRUE(core->Close().ok());
}

}  // namespace
}  // namespace tagfleet::mapper
