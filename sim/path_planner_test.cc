#include "sim/path_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/scenarios.h"

namespace tagfleet::sim {
namespace {

TEST(PathPlannerTest, LoopRouteFollowsGridEdgesAndHasTheRequestedLength) {
  const ScenarioConfig c = *ScenarioByName("supermarket");
  const WaypointGraph& g = c.layout.graph;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng = MakeStream(seed, "test");
    LoopRouteSpec spec = c.loops;
    spec.length_m = 150.0;
    Rng rng_points = rng;
    const std::vector<RoutePoint> points = PlanLoopPoints(g, 0, spec, 0.0, rng_points);
    for (size_t i = 1; i < points.size(); ++i) {
      const double step = (points[i].xy_m - points[i - 1].xy_m).norm();
      // Neighbouring nodes only: one grid pitch along x or y.
      const bool along_x = std::abs(points[i].xy_m.y() - points[i - 1].xy_m.y()) < 1e-9;
      const bool along_y = std::abs(points[i].xy_m.x() - points[i - 1].xy_m.x()) < 1e-9;
      ASSERT_TRUE(along_x || along_y);
      ASSERT_NEAR(step, 4.7, 1e-9);
    }
    const Route route = PlanLoopRoute(g, 0, spec, rng);
    EXPECT_NEAR(route.DriveLengthM(), 150.0, 1e-9);
  }
}

TEST(PathPlannerTest, LoopRouteMostlyKeepsOneSenseOfRotation) {
  const ScenarioConfig c = *ScenarioByName("supermarket");
  const WaypointGraph& g = c.layout.graph;
  int majority = 0, total = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng = MakeStream(seed, "test");
    LoopRouteSpec spec = c.loops;
    spec.length_m = 300.0;
    const auto pts = PlanLoopPoints(g, 0, spec, 0.0, rng);
    // Sum of signed turns: laps in one sense add up to multiples of 2 pi.
    int left = 0, right = 0;
    for (size_t i = 2; i < pts.size(); ++i) {
      const Eigen::Vector2d a = pts[i - 1].xy_m - pts[i - 2].xy_m,
                            b = pts[i].xy_m - pts[i - 1].xy_m;
      const double cross = a.x() * b.y() - a.y() * b.x();
      if (cross > 1e-9) ++left;
      if (cross < -1e-9) ++right;
    }
    majority += std::max(left, right);
    total += left + right;
  }
  EXPECT_GT(static_cast<double>(majority) / total, 0.65);
}

TEST(PathPlannerTest, CorridorRouteGoesBackAndForthInsideTheCorridor) {
  CorridorRouteSpec spec;
  spec.length_m = 200.0;
  Rng rng = MakeStream(4, "test");
  const Route route = PlanCorridorRoute(spec, rng);
  EXPECT_NEAR(route.DriveLengthM(), 200.0, 1e-9);
  EXPECT_GT(route.runs.size(), 5u);
  for (const DriveRun& run : route.runs) {
    const auto a = run.path.At(0.0), b = run.path.At(run.length_m);
    EXPECT_GE(std::min(a.position_m.x(), b.position_m.x()), spec.x_min_m - 1e-9);
    EXPECT_LE(std::max(a.position_m.x(), b.position_m.x()), spec.x_max_m + 1e-9);
  }
}

}  // namespace
}  // namespace tagfleet::sim
