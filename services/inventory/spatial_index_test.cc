// The grid index against brute force over random points, moves, removals and queries.
#include "services/inventory/spatial_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace tagfleet::inventory {
namespace {

struct Point {
  bool present = false;
  double x = 0.0;
  double y = 0.0;
};

std::set<uint32_t> BruteBox(const std::vector<Point>& pts, double x0, double y0, double x1,
                            double y1) {
  std::set<uint32_t> out;
  for (uint32_t i = 0; i < pts.size(); ++i) {
    const Point& p = pts[i];
    if (p.present && p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1) out.insert(i);
  }
  return out;
}

std::set<uint32_t> BruteDisc(const std::vector<Point>& pts, double cx, double cy, double r) {
  std::set<uint32_t> out;
  for (uint32_t i = 0; i < pts.size(); ++i) {
    const Point& p = pts[i];
    const double dx = p.x - cx, dy = p.y - cy;
    if (p.present && dx * dx + dy * dy <= r * r) out.insert(i);
  }
  return out;
}

// A coordinate from a mix that stresses the grid: on cell edges, negative, clustered, far out.
double RandomCoordinate(std::mt19937_64& rng, double cell) {
  std::uniform_int_distribution<int> pick(0, 4);
  switch (pick(rng)) {
    case 0:  // Exactly on a cell boundary.
      return cell * std::uniform_int_distribution<int>(-20, 20)(rng);
    case 1:  // A dense cluster across the origin.
      return std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
    case 2:  // Far from the origin.
      return std::uniform_real_distribution<double>(-1.0e6, 1.0e6)(rng);
    default:
      return std::uniform_real_distribution<double>(-50.0, 50.0)(rng);
  }
}

class SpatialIndexPropertyTest : public ::testing::TestWithParam<double> {};

TEST_P(SpatialIndexPropertyTest, QueriesEqualBruteForceUnderUpdates) {
  const double cell = GetParam();
  std::mt19937_64 rng(20240611);
  SpatialIndex index(cell);
  std::vector<Point> pts(400);
  std::uniform_int_distribution<uint32_t> any_id(0, static_cast<uint32_t>(pts.size() - 1));
  std::uniform_int_distribution<int> op(0, 9);
  int queries = 0;
  for (int step = 0; step < 6000; ++step) {
    const uint32_t id = any_id(rng);
    const int o = op(rng);
    if (o <= 4) {  // Insert or move.
      pts[id] = {true, RandomCoordinate(rng, cell), RandomCoordinate(rng, cell)};
      index.Upsert(id, pts[id].x, pts[id].y);
    } else if (o == 5) {
      EXPECT_EQ(index.Remove(id), pts[id].present);
      pts[id].present = false;
    } else {
      ++queries;
      std::set<uint32_t> got;
      if (o <= 7) {
        double x0 = RandomCoordinate(rng, cell), x1 = RandomCoordinate(rng, cell);
        double y0 = RandomCoordinate(rng, cell), y1 = RandomCoordinate(rng, cell);
        if (o == 7) {  // Corners on points: the box is closed.
          const Point& p = pts[any_id(rng)];
          x0 = x1 = p.x;
          y0 = p.y;
        }
        if (x0 > x1) std::swap(x0, x1);
        if (y0 > y1) std::swap(y0, y1);
        index.ForEachInBox(x0, y0, x1, y1, [&](uint32_t i, double x, double y) {
          EXPECT_TRUE(got.insert(i).second) << "id " << i << " reported twice";
          EXPECT_EQ(x, pts[i].x);
          EXPECT_EQ(y, pts[i].y);
        });
        ASSERT_EQ(got, BruteBox(pts, x0, y0, x1, y1))
            << "step " << step << " box " << x0 << " " << y0 << " " << x1 << " " << y1;
      } else {
        const double cx = RandomCoordinate(rng, cell), cy = RandomCoordinate(rng, cell);
        std::uniform_int_distribution<int> r_kind(0, 2);
        double r;
        switch (r_kind(rng)) {
          case 0:
            r = 0.0;
            break;
          case 1:  // Reaches a point exactly: the disc is closed.
            r = std::hypot(pts[id].x - cx, pts[id].y - cy);
            break;
          default:
            r = std::uniform_real_distribution<double>(0.0, 2000.0)(rng);
        }
        index.ForEachInDisc(cx, cy, r, [&](uint32_t i, double, double) {
          EXPECT_TRUE(got.insert(i).second) << "id " << i << " reported twice";
        });
        ASSERT_EQ(got, BruteDisc(pts, cx, cy, r))
            << "step " << step << " disc " << cx << " " << cy << " " << r;
      }
    }
    const size_t present =
        std::count_if(pts.begin(), pts.end(), [](const Point& p) { return p.present; });
    ASSERT_EQ(index.size(), present);
  }
  EXPECT_GT(queries, 1500);
}

INSTANTIATE_TEST_SUITE_P(CellSizes, SpatialIndexPropertyTest,
                         ::testing::Values(SpatialIndex::kMinCellSizeM, 0.5, 2.0, 37.0));

TEST(SpatialIndexTest, EmptyCellsAreDroppedSoQueriesStayCheap) {
  SpatialIndex index(1.0);
  index.Upsert(0, 0.5, 0.5);
  index.Upsert(1, 10.5, 0.5);
  EXPECT_EQ(index.num_cells(), 2u);
  index.Upsert(1, 0.6, 0.6);  // Moves into the first cell.
  EXPECT_EQ(index.num_cells(), 1u);
  EXPECT_TRUE(index.Remove(0));
  EXPECT_TRUE(index.Remove(1));
  EXPECT_FALSE(index.Remove(1));
  EXPECT_EQ(index.num_cells(), 0u);
  EXPECT_EQ(index.size(), 0u);
}

TEST(SpatialIndexTest, InvertedBoxAndNegativeRadiusFindNothing) {
  SpatialIndex index(2.0);
  index.Upsert(7, 1.0, 1.0);
  int found = 0;
  index.ForEachInBox(2.0, 0.0, 0.0, 2.0, [&](uint32_t, double, double) { ++found; });
  index.ForEachInDisc(1.0, 1.0, -1.0, [&](uint32_t, double, double) { ++found; });
  EXPECT_EQ(found, 0);
  index.ForEachInDisc(1.0, 1.0, 0.0, [&](uint32_t id, double, double) { found += id; });
  EXPECT_EQ(found, 7);
}

TEST(SpatialIndexTest, HugeQueryOverFewPointsWalksOccupiedCells) {
  // 10^6 m around the origin in 0.01 m cells is 10^16 cells; the answer must still come.
  SpatialIndex index(SpatialIndex::kMinCellSizeM);
  index.Upsert(0, -999999.0, 999999.0);
  index.Upsert(1, 3.0, 4.0);
  std::set<uint32_t> got;
  index.ForEachInBox(-1.0e6, -1.0e6, 1.0e6, 1.0e6,
                     [&](uint32_t i, double, double) { got.insert(i); });
  EXPECT_EQ(got, (std::set<uint32_t>{0, 1}));
  got.clear();
  index.ForEachInDisc(0.0, 0.0, 5.0, [&](uint32_t i, double, double) { got.insert(i); });
  EXPECT_EQ(got, (std::set<uint32_t>{1}));
}

}  // namespace
}  // namespace tagfleet::inventory
