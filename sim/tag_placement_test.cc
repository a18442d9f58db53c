#include "sim/tag_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/scenarios.h"

namespace tagfleet::sim {
namespace {

TEST(TagPlacementTest, EpcsAreFixedPrefixScenarioAndSerial) {
  EXPECT_EQ(MakeEpc(1, 0).ToString(), "30F4257B0100000000000000");
  EXPECT_EQ(MakeEpc(4, 2999).ToString(), "30F4257B0400000000000BB7");
  EXPECT_NE(MakeEpc(1, 5), MakeEpc(2, 5));
}

TEST(TagPlacementTest, TagsSitOnShelfFacesAtShelfHeights) {
  const ScenarioConfig c = *ScenarioByName("supermarket");
  Rng rng = MakeStream(1, "tags");
  const std::vector<SimTag> tags = PlaceTags(c.layout, c.tags, c.epc_code, rng);
  ASSERT_EQ(tags.size(), 420u);
  std::set<slam::Epc> epcs;
  for (const SimTag& t : tags) {
    epcs.insert(t.epc);
    EXPECT_GE(t.position_m.z(), c.tags.z_min_m);
    EXPECT_LE(t.position_m.z(), c.tags.z_max_m);
    EXPECT_NEAR(t.facing.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t.dipole_axis.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t.dipole_axis.dot(t.facing), 0.0, 1e-12);  // in the surface plane
    EXPECT_GE(t.mounting_loss_db, 0.0);
    // In free space, just in front of a face.
    const Eigen::Vector2d xy = t.position_m.head<2>();
    EXPECT_FALSE(c.layout.InsideObstacle(xy));
    double nearest = 1e9;
    for (const ShelfFace& f : c.layout.faces) {
      const Eigen::Vector2d d = f.b_m - f.a_m;
      const double u = std::clamp((xy - f.a_m).dot(d) / d.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (f.a_m + u * d - xy).norm());
    }
    EXPECT_NEAR(nearest, c.tags.face_offset_m, 1e-9);
  }
  EXPECT_EQ(epcs.size(), tags.size());
}

TEST(TagPlacementTest, WarehouseTagsSitAtPalletLevels) {
  const ScenarioConfig c = *ScenarioByName("warehouse");
  Rng rng = MakeStream(1, "tags");
  const std::vector<SimTag> tags = PlaceTags(c.layout, c.tags, c.epc_code, rng);
  ASSERT_EQ(tags.size(), 3000u);
  for (const SimTag& t : tags) {
    double nearest = 1e9;
    for (const double level : c.tags.z_levels_m)
      nearest = std::min(nearest, std::abs(t.position_m.z() - level));
    EXPECT_LE(nearest, c.tags.z_level_jitter_m + 1e-12);
  }
}

}  // namespace
}  // namespace tagfleet::sim
