#include "sim/inventory_timeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "io/tag_truth_at.h"
#include "sim/scenarios.h"

namespace tagfleet::sim {
namespace {

struct Fixture {
  ScenarioConfig config;
  std::vector<SimTag> tags;
};

Fixture Warehouse(uint64_t seed) {
  Fixture f{*ScenarioByName("warehouse"), {}};
  Rng rng = MakeStream(seed, "tags");
  f.tags = PlaceTags(f.config.layout, f.config.tags, f.config.epc_code, rng);
  return f;
}

InventoryTimeline Build(const Fixture& f, const InventoryChangeOptions& o, uint64_t seed) {
  Rng rng = MakeStream(seed, "inventory");
  return BuildInventoryTimeline(f.config.layout, f.config.tags, f.config.epc_code, f.tags, o, rng);
}

std::vector<io::TagTruth> Truth(const std::vector<SimTag>& tags) {
  std::vector<io::TagTruth> out;
  for (const SimTag& t : tags) out.push_back({t.epc, t.position_m.x(), t.position_m.y()});
  return out;
}

TEST(InventoryTimelineTest, NoRatesNoChanges) {
  const Fixture f = Warehouse(1);
  InventoryChangeOptions o;
  o.horizon_h = 100;
  const InventoryTimeline t = Build(f, o, 1);
  EXPECT_TRUE(t.changes.empty());
  ASSERT_EQ(t.versions.size(), f.tags.size());
  for (size_t i = 0; i < f.tags.size(); ++i) {
    EXPECT_EQ(t.versions[i].index, i);
    EXPECT_EQ(t.versions[i].tag.epc, f.tags[i].epc);
    EXPECT_TRUE(t.versions[i].ValidAt(-1e12) && t.versions[i].ValidAt(1e12));
  }
}

TEST(InventoryTimelineTest, CountsPerHourAreTheRatesOfTheTagsPresent) {
  const Fixture f = Warehouse(2);
  InventoryChangeOptions o{0.05, 0.02, 0.01, 6};
  const InventoryTimeline t = Build(f, o, 2);
  io::Dataset d;
  d.tag_truth = Truth(f.tags);
  d.tag_changes = t.changes;
  size_t moves = 0, removals = 0, additions = 0;
  for (int hour = 0; hour < o.horizon_h; ++hour) {
    const double present = static_cast<double>(io::TagTruthAt(d, hour * 3600.0 - 1e-9).size());
    std::map<slam::TagChangeKind, int> in_hour;
    for (const auto& c : t.changes) {
      if (c.stamp_s >= hour * 3600.0 && c.stamp_s < (hour + 1) * 3600.0) ++in_hour[c.kind];
    }
    const auto near = [](int n, double expected) {
      return n == std::floor(expected) || n == std::ceil(expected);
    };
    EXPECT_TRUE(near(in_hour[slam::TagChangeKind::kMoved], o.moves_per_hour * present)) << hour;
    EXPECT_TRUE(near(in_hour[slam::TagChangeKind::kMissing], o.removals_per_hour * present))
        << hour;
    EXPECT_TRUE(near(in_hour[slam::TagChangeKind::kAppeared], o.additions_per_hour * 3000.0))
        << hour;
    moves += in_hour[slam::TagChangeKind::kMoved];
    removals += in_hour[slam::TagChangeKind::kMissing];
    additions += in_hour[slam::TagChangeKind::kAppeared];
  }
  EXPECT_EQ(t.moves, moves);
  EXPECT_EQ(t.removals, removals);
  EXPECT_EQ(t.additions, additions);
  EXPECT_EQ(t.changes.size(), moves + removals + additions);
  EXPECT_GT(moves, 700u);  // 0.05 x ~3000 x 6
}

TEST(InventoryTimelineTest, ChangesAreATimeOrderedValidSequenceWithinTheHorizon) {
  const Fixture f = Warehouse(3);
  const InventoryTimeline t = Build(f, {0.3, 0.05, 0.05, 4}, 3);
  io::TagChangeChecker checker(Truth(f.tags));
  for (const auto& c : t.changes) {
    EXPECT_FALSE(checker.Apply(c).has_value()) << c.epc.ToString();
    EXPECT_GE(c.stamp_s, 0.0);
    EXPECT_LT(c.stamp_s, 4 * 3600.0);
  }
}

TEST(InventoryTimelineTest, VersionsMatchTheChangesAndTagsMoveToAnotherShelfFreePlace) {
  const Fixture f = Warehouse(4);
  const Layout& layout = f.config.layout;
  const InventoryTimeline t = Build(f, {0.4, 0.05, 0.05, 3}, 4);
  std::map<slam::Epc, std::vector<const TagVersion*>> by_epc;
  std::set<slam::TagIndex> indices_of_added;
  for (const TagVersion& v : t.versions) by_epc[v.tag.epc].push_back(&v);
  std::map<slam::Epc, size_t> next_version;
  int moved_twice = 0;
  for (const auto& c : t.changes) {
    auto& list = by_epc[c.epc];
    size_t& k = next_version[c.epc];
    if (c.kind == slam::TagChangeKind::kMissing) {
      ASSERT_LT(k, list.size());
      EXPECT_EQ(list[k]->until_s, c.stamp_s);
      continue;
    }
    if (c.kind == slam::TagChangeKind::kMoved) {
      ASSERT_LT(k + 1, list.size());
      const TagVersion& before = *list[k];
      const TagVersion& after = *list[k + 1];
      EXPECT_EQ(before.until_s, c.stamp_s);
      EXPECT_EQ(after.from_s, c.stamp_s);
      EXPECT_EQ(after.index, before.index);
      EXPECT_EQ(after.tag.mounting_loss_db, before.tag.mounting_loss_db);
      EXPECT_NE(layout.faces[after.tag.face].obstacle, layout.faces[before.tag.face].obstacle);
      EXPECT_EQ(after.tag.position_m.x(), c.x_m);
      EXPECT_EQ(after.tag.position_m.y(), c.y_m);
      // Every tag present at the moment of the move is at least the spacing away.
      for (const TagVersion& other : t.versions) {
        if (&other == &after || !other.ValidAt(c.stamp_s)) continue;
        EXPECT_GE((other.tag.position_m - after.tag.position_m).norm(), kMinTagSpacingM);
      }
      if (k >= 1) ++moved_twice;
      ++k;
      continue;
    }
    // Appeared: a new EPC of the scenario's syntax, indexed after the initial tags.
    ASSERT_EQ(k, 0u);
    EXPECT_EQ(list[0]->from_s, c.stamp_s);
    EXPECT_GE(list[0]->index, f.tags.size());
    EXPECT_TRUE(indices_of_added.insert(list[0]->index).second);
    EXPECT_EQ(c.epc.ToString().substr(0, 10), f.tags[0].epc.ToString().substr(0, 10));
    EXPECT_EQ(list[0]->tag.position_m.x(), c.x_m);
  }
  EXPECT_GT(moved_twice, 0);  // A tag can move more than once.
  EXPECT_EQ(indices_of_added.size(), t.additions);
  if (!indices_of_added.empty()) {
    EXPECT_EQ(*indices_of_added.begin(), f.tags.size());
    EXPECT_EQ(*indices_of_added.rbegin(), f.tags.size() + t.additions - 1);
  }
}

TEST(InventoryTimelineTest, SameSeedSameTimeline) {
  const Fixture f = Warehouse(5);
  const InventoryTimeline a = Build(f, {0.1, 0.1, 0.1, 2}, 5);
  const InventoryTimeline b = Build(f, {0.1, 0.1, 0.1, 2}, 5);
  EXPECT_EQ(a.changes, b.changes);
  const InventoryTimeline c = Build(f, {0.1, 0.1, 0.1, 2}, 6);
  EXPECT_NE(a.changes, c.changes);
}

}  // namespace
}  // namespace tagfleet::sim
