#include "sim/route.h"

#include <gtest/gtest.h>

namespace tagfleet::sim {
namespace {

TEST(RouteTest, SplitsWhereTheRouteTurnsBack) {
  const Route r = BuildRoute({{{0, 0}}, {{5, 0}, 4.0}, {{1, 0}}, {{1, 3}}}, 0.5, 1000.0);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_NEAR(r.runs[0].length_m, 5.0, 1e-12);
  // The stop at the turning point belongs to the first run's end.
  ASSERT_EQ(r.runs[0].stops.size(), 1u);
  EXPECT_NEAR(r.runs[0].stops[0].s_m, 5.0, 1e-12);
  EXPECT_TRUE(r.runs[1].stops.empty());
}

TEST(RouteTest, CutsAfterTheMaximumLength) {
  const Route r = BuildRoute({{{0, 0}}, {{5, 0}}, {{0, 0}}, {{5, 0}}}, 0.5, 7.5);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_NEAR(r.DriveLengthM(), 7.5, 1e-12);
}

}  // namespace
}  // namespace tagfleet::sim
