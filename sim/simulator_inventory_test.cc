// The simulator with an inventory that changes during the run (sim/inventory_change_options.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "io/dataset.h"
#include "io/dataset_compare.h"
#include "io/dataset_test_util.h"
#include "io/tag_truth_at.h"
#include "sim/simulator.h"

namespace tagfleet::sim {
namespace {

SimulationOptions Options(int robots, double length_m, InventoryChangeOptions changes = {}) {
  SimulationOptions o;
  o.scenario = "warehouse";
  o.seed = 7;
  o.robots = robots;
  o.length_m = length_m;
  o.inventory_changes = changes;
  return o;
}

SimulationResult Simulated(const SimulationOptions& o) {
  StatusOr<SimulationResult> r = Simulate(o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value();
}

// Rates far above any warehouse's, so that a short run sees many changes.
const InventoryChangeOptions kBusy{1.0, 0.5, 0.5, 1};

TEST(SimulatorInventoryTest, ZeroRatesGiveTheStaticSimulation) {
  const SimulationResult plain = Simulated(Options(2, 80.0));
  InventoryChangeOptions zero;
  zero.horizon_h = 50;
  const SimulationResult explicit_zero = Simulated(Options(2, 80.0, zero));
  EXPECT_EQ(io::DatasetDifference(plain.dataset, explicit_zero.dataset), "");
  EXPECT_TRUE(explicit_zero.dataset.tag_changes.empty());
  EXPECT_EQ(plain.dataset.tags.epcs(), explicit_zero.dataset.tags.epcs());
  EXPECT_FALSE(explicit_zero.summary.changes_enabled);
  EXPECT_THAT(FormatSummary(explicit_zero.summary),
              ::testing::Not(::testing::HasSubstr("inventory")));
}

TEST(SimulatorInventoryTest, ChangesLeaveMotionAndTagsAtTheStartAlone) {
  const SimulationResult plain = Simulated(Options(2, 80.0));
  const SimulationResult busy = Simulated(Options(2, 80.0, kBusy));
  EXPECT_NE(io::DatasetDifference(plain.dataset, busy.dataset), "");
  // Without the reads and the changes, the two are the same (odometry, ground truth, tags.csv).
  io::Dataset a = plain.dataset, b = busy.dataset;
  a.inquiries.clear();
  b.inquiries.clear();
  b.tag_changes.clear();
  EXPECT_EQ(io::DatasetDifference(a, b), "");
  const SimulationSummary& s = busy.summary;
  EXPECT_TRUE(s.changes_enabled);
  EXPECT_GT(s.tags_moved, 2000u);
  EXPECT_GT(s.tags_removed, 1000u);
  EXPECT_EQ(s.tags_added, 1500u);
  EXPECT_EQ(busy.dataset.tag_changes.size(), s.tags_moved + s.tags_removed + s.tags_added);
  EXPECT_THAT(FormatSummary(s),
              ::testing::HasSubstr(
                  "inventory changes over the first 1 h: " + std::to_string(s.tags_moved) +
                  " moved, " + std::to_string(s.tags_removed) + " missing, 1500 appeared"));
}

TEST(SimulatorInventoryTest, AddingARobotChangesNeitherTheChangesNorTheOtherRobots) {
  const SimulationResult one = Simulated(Options(1, 60.0, kBusy));
  const SimulationResult three = Simulated(Options(3, 60.0, kBusy));
  EXPECT_EQ(one.dataset.tag_changes, three.dataset.tag_changes);
  std::vector<slam::Inquiry> r1;
  for (const auto& q : three.dataset.inquiries) {
    if (q.robot == "r1") r1.push_back(q);
  }
  EXPECT_EQ(one.dataset.inquiries, r1);
}

// Every read is of a tag present at the inquiry's stamp, within reading range of where the tag
// is then: never a removed tag after its removal, an added one before its addition, or a moved
// one at its old place after the move.
TEST(SimulatorInventoryTest, ReadsSeeEachTagWhereItIsAtTheStamp) {
  const SimulationResult r = Simulated(Options(2, 150.0, kBusy));
  const io::Dataset& d = r.dataset;
  // Per tag index: (from, until, x, y) of each place it had.
  struct Span {
    double from_s, until_s, x_m, y_m;
  };
  std::map<slam::TagIndex, std::vector<Span>> spans;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < d.tag_truth.size(); ++i) {
    spans[static_cast<slam::TagIndex>(i)].push_back(
        {-kInf, kInf, d.tag_truth[i].x_m, d.tag_truth[i].y_m});
  }
  for (const auto& c : d.tag_changes) {
    const slam::TagIndex tag = *d.tags.Find(c.epc);
    auto& list = spans[tag];
    if (!list.empty() && list.back().until_s == kInf) list.back().until_s = c.stamp_s;
    if (c.kind != slam::TagChangeKind::kMissing) list.push_back({c.stamp_s, kInf, c.x_m, c.y_m});
  }
  size_t moved_reads_checked = 0, reads_after_change = 0;
  std::map<std::string, slam::Trajectory> truth;
  for (const std::string& robot : d.Robots()) truth[robot] = d.GroundTruthOf(robot);
  for (const auto& q : d.inquiries) {
    const slam::Pose2 pose = truth[q.robot].At(q.stamp_s);
    for (const auto& antenna : q.fingerprint.antennas) {
      for (const auto& c : antenna) {
        const Span* at = nullptr;
        for (const Span& s : spans[c.tag]) {
          if (q.stamp_s >= s.from_s && q.stamp_s < s.until_s) at = &s;
        }
        ASSERT_NE(at, nullptr) << "read of tag " << d.tags.epc(c.tag).ToString()
                               << " while it is not there, t " << q.stamp_s;
        // Antennas sit within 0.25 m of the robot's centre and read at most 10 m; the slots of
        // one inquiry span 0.72 s at under 1 m/s.
        EXPECT_LT(std::hypot(at->x_m - pose.x_m, at->y_m - pose.y_m), 11.0);
        if (at->from_s > -kInf) ++reads_after_change;
        if (spans[c.tag].size() > 1 && at->from_s > -kInf) ++moved_reads_checked;
      }
    }
  }
  EXPECT_GT(reads_after_change, 100u);
  EXPECT_GT(moved_reads_checked, 50u);
}

TEST(SimulatorInventoryTest, WrittenDatasetReadsBackExactlyWithTheSameTagIndices) {
  const SimulationResult r = Simulated(Options(2, 60.0, kBusy));
  io::testing::ScopedTempDir dir;
  ASSERT_TRUE(io::WriteDataset(r.dataset, dir.path()).ok());
  StatusOr<io::Dataset> read = io::ReadDataset(dir.path());
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(io::DatasetDifference(r.dataset, *read), "");
  EXPECT_EQ(read->tag_changes, r.dataset.tag_changes);
  // The appeared tags that were read come in the same index order as the simulator's.
  const size_t n = std::min(read->tags.size(), r.dataset.tags.size());
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(read->tags.epc(static_cast<slam::TagIndex>(i)),
              r.dataset.tags.epc(static_cast<slam::TagIndex>(i)));
  }
  EXPECT_EQ(read->tags.size(), r.dataset.tags.size());
}

TEST(SimulatorInventoryTest, BadRatesAreRejectedNamingTheOption) {
  SimulationOptions o = Options(1, 50.0);
  o.inventory_changes.moves_per_hour = -0.1;
  EXPECT_THAT(ValidateOptions(o).message(), ::testing::HasSubstr("--moves-per-hour"));
  o = Options(1, 50.0);
  o.inventory_changes.removals_per_hour = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ValidateOptions(o).message(), ::testing::HasSubstr("--removals-per-hour"));
  o = Options(1, 50.0);
  o.inventory_changes.additions_per_hour = 1.5;
  EXPECT_THAT(ValidateOptions(o).message(), ::testing::HasSubstr("--additions-per-hour"));
  o = Options(1, 50.0);
  o.inventory_changes.horizon_h = 0;
  EXPECT_THAT(ValidateOptions(o).message(), ::testing::HasSubstr("--change-horizon-h"));
  EXPECT_EQ(Simulate(o).status().code(), StatusCode::kInvalidArgument);
  o.inventory_changes = {1.0, 1.0, 1.0, 1000};
  EXPECT_TRUE(ValidateOptions(o).ok());
}

}  // namespace
}  // namespace tagfleet::sim
