#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_map.h"

namespace tagfleet::slam {
namespace {

// The test world: two parallel 30 m aisles 20 m apart (y = 0 and y = 20), tags on both sides of
// each at 1.2 m; antenna 0 looks left, antenna 1 right.
double TrueRate(int antenna, const Eigen::Vector2d& local) {
  const double side = antenna == 0 ? local.y() : -local.y();
  if (side <= 0.0) return 0.0;
  const double d = local.norm();
  return 0.9 * std::exp(-d * d / (2.0 * 1.5 * 1.5));
}

struct Tag {
  Eigen::Vector2d place;
  bool present = true;
};

Fingerprint Read(const Pose2& pose, const std::vector<Tag>& tags, std::mt19937& rng) {
  Fingerprint f;
  f.antennas.resize(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Pose2 inv = pose.Inverse();
  for (size_t k = 0; k < tags.size(); ++k) {
    if (!tags[k].present) continue;
    const Eigen::Vector2d local = inv.TransformPoint(tags[k].place);
    for (int a = 0; a < 2; ++a) {
      uint32_t count = 0;
      for (int r = 0; r < 8; ++r) count += u(rng) < TrueRate(a, local);
      if (count) f.antennas[a].push_back({static_cast<TagIndex>(k), count});
    }
  }
  return f;
}

std::vector<Tag> AisleTags(double aisle_y, std::mt19937& rng) {
  std::vector<Tag> tags;
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (double x = 2.0; x < 28.0; x += 1.0) {
    tags.push_back({{x + jitter(rng), aisle_y + 1.2 + jitter(rng)}});
    tags.push_back({{x + jitter(rng), aisle_y - 1.2 + jitter(rng)}});
  }
  return tags;
}

DetectionModel TrainModel() {
  std::mt19937 rng(1);
  const std::vector<Tag> tags = AisleTags(0.0, rng);
  std::vector<Eigen::Vector2d> places;
  for (const Tag& t : tags) places.push_back(t.place);
  DetectionModelTrainer trainer(2, DetectionModelOptions{});
  for (int p = 0; p < 6; ++p) {
    for (double s = 0.0; s <= 30.0; s += 0.3) {
      const Pose2 pose = p % 2 == 0 ? Pose2(s, 0.0, 0.0) : Pose2(30.0 - s, 0.0, M_PI);
      trainer.Add(pose, Read(pose, tags, rng), places);
    }
  }
  return trainer.Fit();
}

// Drives one robot through the aisles, a round of the map after every pass.
class World {
 public:
  explicit World(std::vector<Tag> tags)
      : tags_(std::move(tags)), model_(TrainModel()), map_(model_, Options()) {}

  static TagMapOptions Options() {
    TagMapOptions options;
    options.changes.enabled = true;
    options.max_visits = kLifelongMaxVisits;
    return options;
  }

  // One pass along the aisle at `aisle_y` (alternating direction), 30 s after the last.
  void Pass(double aisle_y) {
    const bool forward = passes_++ % 2 == 0;
    stamp_ += 30.0;
    for (double s = 0.0; s <= 30.0; s += 0.3) {
      const Pose2 pose = forward ? Pose2(s, aisle_y, 0.0) : Pose2(30.0 - s, aisle_y, M_PI);
      map_.AddInquiry({0, index_++}, stamp_, Read(pose, tags_, rng_), pose);
      stamp_ += 0.3;
    }
    map_.Recompute();
  }
  void PassBoth(int times) {
    for (int i = 0; i < times; ++i) {
      Pass(0.0);
      Pass(20.0);
    }
  }

  std::vector<Tag>& tags() { return tags_; }
  TagMap& map() { return map_; }
  double stamp() const { return stamp_; }
  // The changes logged per tag.
  std::map<TagIndex, std::vector<TagChange>> ChangesByTag() const {
    std::map<TagIndex, std::vector<TagChange>> out;
    for (const TagChange& c : map_.changes()) out[c.tag].push_back(c);
    return out;
  }

 private:
  std::vector<Tag> tags_;
  DetectionModel model_;
  TagMap map_;
  std::mt19937 rng_{7};
  uint32_t index_ = 0;
  int passes_ = 0;
  double stamp_ = 0.0;
};

std::vector<Tag> TwoAisles() {
  std::mt19937 rng(2);
  std::vector<Tag> tags = AisleTags(0.0, rng);
  for (const Tag& t : AisleTags(20.0, rng)) tags.push_back(t);
  return tags;
}

TEST(TagPassesTest, SplitsARobotsInquiriesAtGapsAndRatesEachPass) {
  const DetectionModel model = TrainModel();
  const Eigen::Vector2d tag(10.0, 1.2);
  std::vector<PassInquiry> inquiries;
  // Robot 0: a close pass, then 60 s later one 6 m away (beyond what the antennas hear).
  for (double s = 5.0; s <= 15.0; s += 0.3) inquiries.push_back({0, s, Pose2(s, 0.0, 0.0), true});
  for (double s = 5.0; s <= 15.0; s += 0.3)
    inquiries.push_back({0, 60.0 + s, Pose2(s, -6.0, 0.0), false});
  // Robot 1, interleaved in time with robot 0's first pass.
  for (double s = 5.0; s <= 15.0; s += 0.3)
    inquiries.push_back({1, s + 1.0, Pose2(s, 0.0, 0.0), false});
  const std::vector<TagPass> passes = SplitIntoPasses(inquiries, tag, model);
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_EQ(passes[0].robot, 0u);
  EXPECT_TRUE(passes[0].detected);
  EXPECT_GT(passes[0].detect_probability, 0.99);
  EXPECT_EQ(passes[1].robot, 1u);
  EXPECT_FALSE(passes[1].detected);
  EXPECT_GT(passes[1].detect_probability, 0.99);
  EXPECT_EQ(passes[2].robot, 0u);
  EXPECT_NEAR(passes[2].start_s, 65.0, 1e-9);
  EXPECT_LT(passes[2].detect_probability, 0.5);
}

TEST(TagPassesTest, InquiriesAtOneSpotCountAsOne) {
  const DetectionModel model = TrainModel();
  // Ahead and to the left, far enough that one inquiry often misses it.
  const Eigen::Vector2d tag(2.8, 1.2);
  std::vector<PassInquiry> one{{0, 0.0, Pose2(0.0, 0.0, 0.0), false}};
  std::vector<PassInquiry> many;
  for (int i = 0; i < 50; ++i) many.push_back({0, 0.2 * i, Pose2(0.0, 0.0, 0.0), false});
  const double p1 = SplitIntoPasses(one, tag, model)[0].detect_probability;
  const double p50 = SplitIntoPasses(many, tag, model)[0].detect_probability;
  EXPECT_GT(p1, 0.05);
  EXPECT_LT(p1, 0.9);
  EXPECT_NEAR(p50, p1, 1e-9);
}

TEST(TagMapChangesTest, AnUnchangedInventoryGivesNoChanges) {
  World world(TwoAisles());
  world.PassBoth(10);
  EXPECT_TRUE(world.map().changes().empty());
  for (const auto& [tag, e] : world.map().entries()) EXPECT_EQ(e.state, TagState::kPresent);
}

TEST(TagMapChangesTest, ARemovedTagIsMissingAfterThreePassesThatWouldHaveReadIt) {
  World world(TwoAisles());
  world.PassBoth(3);
  const TagIndex gone = 10;
  world.tags()[gone].present = false;
  const double removed_s = world.stamp();
  world.Pass(0.0);
  world.Pass(0.0);
  EXPECT_TRUE(world.map().changes().empty());  // Two passes are not enough.
  world.Pass(0.0);
  const auto changes = world.ChangesByTag();
  ASSERT_EQ(changes.size(), 1u);
  ASSERT_EQ(changes.count(gone), 1u);
  const TagChange& c = changes.at(gone).front();
  EXPECT_EQ(c.kind, TagChangeKind::kMissing);
  EXPECT_GT(c.change_s, removed_s);
  EXPECT_GE(c.detected_s, c.change_s);
  EXPECT_LT((Eigen::Vector2d(c.old_x_m, c.old_y_m) - world.tags()[gone].place).norm(), 0.6);
  EXPECT_EQ(c.seq, 1u);
  EXPECT_EQ(world.map().entries().at(gone).state, TagState::kMissing);
  // It stays missing, at its last place, and is not reported twice.
  world.PassBoth(2);
  EXPECT_EQ(world.map().changes().size(), 1u);
  EXPECT_EQ(world.map().entries().at(gone).state, TagState::kMissing);
  EXPECT_NEAR(world.map().entries().at(gone).estimate.mean.x(), c.old_x_m, 1e-12);
}

TEST(TagMapChangesTest, ATagMovedToAnotherAisleIsReportedAtItsNewPlaceOnTheFirstPass) {
  World world(TwoAisles());
  world.PassBoth(3);
  const TagIndex tag = 10;
  const Eigen::Vector2d old_place = world.tags()[tag].place;
  const Eigen::Vector2d new_place(17.3, 21.2);
  world.tags()[tag].place = new_place;
  const double moved_s = world.stamp();
  world.Pass(20.0);
  const auto changes = world.ChangesByTag();
  ASSERT_EQ(changes.size(), 1u);
  ASSERT_EQ(changes.count(tag), 1u);
  const TagChange& c = changes.at(tag).front();
  EXPECT_EQ(c.kind, TagChangeKind::kMoved);
  EXPECT_GT(c.change_s, moved_s);
  EXPECT_LT((Eigen::Vector2d(c.old_x_m, c.old_y_m) - old_place).norm(), 0.6);
  EXPECT_LT((Eigen::Vector2d(c.new_x_m, c.new_y_m) - new_place).norm(), 0.6);
  const TagMapEntry& e = world.map().entries().at(tag);
  EXPECT_EQ(e.state, TagState::kMoved);
  EXPECT_EQ(e.since_s, c.change_s);
  EXPECT_LT((e.estimate.mean - new_place).norm(), 0.6);
  // Passing the old place again does not make it missing: it is mapped at the new one.
  world.PassBoth(3);
  EXPECT_EQ(world.map().changes().size(), 1u);
  EXPECT_LT((world.map().entries().at(tag).estimate.mean - new_place).norm(), 0.6);
}

TEST(TagMapChangesTest, AMissingTagFoundElsewhereHasMoved) {
  World world(TwoAisles());
  world.PassBoth(3);
  const TagIndex tag = 11;
  const Eigen::Vector2d old_place = world.tags()[tag].place;
  const Eigen::Vector2d new_place(6.1, 18.8);
  world.tags()[tag].place = new_place;
  for (int i = 0; i < 3; ++i) world.Pass(0.0);
  world.Pass(20.0);
  const auto changes = world.ChangesByTag();
  ASSERT_EQ(changes.count(tag), 1u);
  ASSERT_EQ(changes.at(tag).size(), 2u);
  EXPECT_EQ(changes.at(tag)[0].kind, TagChangeKind::kMissing);
  const TagChange& moved = changes.at(tag)[1];
  EXPECT_EQ(moved.kind, TagChangeKind::kMoved);
  EXPECT_EQ(moved.change_s, changes.at(tag)[0].change_s);
  EXPECT_LT((Eigen::Vector2d(moved.old_x_m, moved.old_y_m) - old_place).norm(), 0.6);
  EXPECT_LT((Eigen::Vector2d(moved.new_x_m, moved.new_y_m) - new_place).norm(), 0.6);
  EXPECT_EQ(world.map().entries().at(tag).state, TagState::kMoved);
}

TEST(TagMapChangesTest, ANewTagWherePassesSawNothingHasAppeared) {
  std::vector<Tag> tags = TwoAisles();
  const TagIndex added = static_cast<TagIndex>(tags.size());
  tags.push_back({{14.2, -1.1}, false});
  World world(std::move(tags));
  world.PassBoth(3);
  world.tags()[added].present = true;
  const double added_s = world.stamp();
  world.Pass(0.0);
  world.Pass(0.0);
  const auto changes = world.ChangesByTag();
  ASSERT_EQ(changes.size(), 1u);
  ASSERT_EQ(changes.count(added), 1u);
  const TagChange& c = changes.at(added).front();
  EXPECT_EQ(c.kind, TagChangeKind::kAppeared);
  EXPECT_GT(c.change_s, added_s);
  EXPECT_LT((Eigen::Vector2d(c.new_x_m, c.new_y_m) - world.tags()[added].place).norm(), 0.6);
  EXPECT_EQ(world.map().entries().at(added).state, TagState::kPresent);
}

TEST(TagMapChangesTest, ATagThatComesBackAppearsAgainAtItsPlace) {
  World world(TwoAisles());
  world.PassBoth(3);
  const TagIndex tag = 12;
  world.tags()[tag].present = false;
  for (int i = 0; i < 3; ++i) world.Pass(0.0);
  world.tags()[tag].present = true;
  world.Pass(0.0);
  const auto changes = world.ChangesByTag();
  ASSERT_EQ(changes.count(tag), 1u);
  ASSERT_EQ(changes.at(tag).size(), 2u);
  EXPECT_EQ(changes.at(tag)[0].kind, TagChangeKind::kMissing);
  EXPECT_EQ(changes.at(tag)[1].kind, TagChangeKind::kAppeared);
  EXPECT_EQ(world.map().entries().at(tag).state, TagState::kPresent);
}

TEST(TagMapChangesTest, SwitchedOffItLogsNothing) {
  std::vector<Tag> tags = TwoAisles();
  DetectionModel model = TrainModel();
  TagMapOptions options;
  options.changes.enabled = false;
  TagMap map(model, options);
  std::mt19937 rng(3);
  uint32_t index = 0;
  double stamp = 0.0;
  for (int p = 0; p < 8; ++p) {
    if (p == 3) tags[10].present = false;
    stamp += 30.0;
    for (double s = 0.0; s <= 30.0; s += 0.3, stamp += 0.3) {
      const Pose2 pose(s, 0.0, 0.0);
      map.AddInquiry({0, index++}, stamp, Read(pose, tags, rng), pose);
    }
    map.Recompute();
  }
  EXPECT_TRUE(map.changes().empty());
  EXPECT_EQ(map.entries().at(10).state, TagState::kPresent);
}

}  // namespace
}  // namespace tagfleet::slam

namespace tagfleet::slam {
namespace {

TEST(TagMapVisitsTest, AnEstimateUsesTheLatestVisitsOnly) {
  std::vector<Tag> tags = TwoAisles();
  DetectionModel model = TrainModel();
  TagMapOptions all_options;
  all_options.max_visits = 0;
  TagMapOptions latest_options;
  latest_options.max_visits = 4;
  TagMap all(model, all_options), latest(model, latest_options);
  std::mt19937 rng(5);
  uint32_t index = 0;
  double stamp = 0.0;
  for (int p = 0; p < 10; ++p) {
    stamp += 30.0;
    for (double s = 0.0; s <= 30.0; s += 0.3, stamp += 0.3, ++index) {
      const Pose2 pose(s, 0.0, 0.0);
      const Fingerprint f = Read(pose, tags, rng);
      all.AddInquiry({0, index}, stamp, f, pose);
      latest.AddInquiry({0, index}, stamp, f, pose);
    }
  }
  all.Recompute();
  latest.Recompute();
  const TagMapEntry& a = all.entries().at(10);
  const TagMapEntry& l = latest.entries().at(10);
  EXPECT_GT(a.num_reads, 2 * l.num_reads);
  EXPECT_GT(l.num_reads, 0);
  EXPECT_LT((l.estimate.mean - tags[10].place).norm(), 0.6);
}

}  // namespace
}  // namespace tagfleet::slam
