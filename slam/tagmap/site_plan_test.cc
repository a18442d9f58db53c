#include "slam/tagmap/site_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tagfleet::slam {
namespace {

double BruteForce(const std::vector<PlanArea>& areas, const Eigen::Vector2d& p, double cap) {
  double best = cap;
  for (PlanArea a : areas) {
    if (a.x0_m > a.x1_m) std::swap(a.x0_m, a.x1_m);
    if (a.y0_m > a.y1_m) std::swap(a.y0_m, a.y1_m);
    const double dx = std::max({a.x0_m - p.x(), 0.0, p.x() - a.x1_m});
    const double dy = std::max({a.y0_m - p.y(), 0.0, p.y() - a.y1_m});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

TEST(SitePlanTest, DistanceIsZeroInsideAndToTheNearestEdgeOrCornerOutside) {
  // Corners in any order.
  const SitePlan plan({{2.0, 1.0, 0.0, 0.0}, {5.0, 0.0, 6.0, 3.0}});
  EXPECT_DOUBLE_EQ(plan.DistanceM({1.0, 0.5}, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(plan.DistanceM({2.0, 1.0}, 10.0), 0.0);                   // On the boundary.
  EXPECT_DOUBLE_EQ(plan.DistanceM({1.0, 1.5}, 10.0), 0.5);                   // Above the first.
  EXPECT_DOUBLE_EQ(plan.DistanceM({3.0, 2.0}, 10.0), std::hypot(1.0, 1.0));  // Its corner.
  EXPECT_DOUBLE_EQ(plan.DistanceM({4.5, 2.0}, 10.0), 0.5);  // The second is nearer.
  EXPECT_DOUBLE_EQ(plan.DistanceM({1.0, 3.0}, 1.0), 1.0);   // Capped.
}

TEST(SitePlanTest, EmptyPlanIsFarEverywhere) {
  const SitePlan plan;
  EXPECT_TRUE(plan.empty());
  EXPECT_DOUBLE_EQ(plan.DistanceM({0.0, 0.0}, 2.5), 2.5);
}

TEST(SitePlanTest, BucketedDistanceEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 40.0), size(0.1, 6.0), q(-10.0, 50.0);
  std::vector<PlanArea> areas;
  for (int k = 0; k < 60; ++k) {
    const double x = pos(rng), y = pos(rng);
    areas.push_back({x, y, x + size(rng), y + size(rng)});
  }
  const SitePlan plan(areas);
  for (double cap : {0.3, 1.0, 3.9, 4.0, 7.5}) {
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector2d p(q(rng), q(rng));
      ASSERT_DOUBLE_EQ(plan.DistanceM(p, cap), BruteForce(areas, p, cap))
          << "cap " << cap << " at " << p.transpose();
    }
  }
}

}  // namespace
}  // namespace tagfleet::slam
