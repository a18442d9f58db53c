#include "sim/tag_grid.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace tagfleet::sim {
namespace {

TEST(TagGridTest, QueryFindsExactlyTheTagsWithinTheRadius) {
  Rng rng = MakeStream(1, "test");
  std::vector<SimTag> tags(500);
  for (auto& t : tags) t.position_m = {Uniform(rng, 0, 40), Uniform(rng, -5, 25), 1.0};
  const TagGrid grid(tags, 2.0);
  std::vector<uint32_t> found;
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector2d c(Uniform(rng, -5, 45), Uniform(rng, -10, 30));
    const double r = Uniform(rng, 0.5, 12.0);
    grid.Query(c, r, &found);
    std::sort(found.begin(), found.end());
    std::vector<uint32_t> brute;
    for (uint32_t i = 0; i < tags.size(); ++i) {
      if ((tags[i].position_m.head<2>() - c).norm() <= r) brute.push_back(i);
    }
    EXPECT_EQ(found, brute);
  }
}

}  // namespace
}  // namespace tagfleet::sim
