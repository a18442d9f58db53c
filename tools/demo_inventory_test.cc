#include "tools/demo_inventory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace tagfleet::tools {
namespace {

transport::TagMapEntryMsg Entry(const char* epc, double x, double y, double var, uint32_t reads) {
  transport::TagMapEntryMsg e;
  e.epc = *slam::Epc::Parse(epc);
  e.x_m = x;
  e.y_m = y;
  e.cov_xx_m2 = var;
  e.cov_yy_m2 = var;
  e.n_reads = reads;
  return e;
}

TEST(DemoInventoryTest, TruthIsMovedIntoTheMapFrameBeforeComparing) {
  io::Dataset d;
  d.tag_truth.push_back({*slam::Epc::Parse("300000000000000000000001"), 1.0, 0.0});
  // Map = truth rotated by 90 degrees and shifted by (10, 0).
  const slam::Pose2 truth_to_map(10.0, 0.0, M_PI / 2);
  auto c = CheckAgainstTruth("where", Entry("300000000000000000000001", 10.0, 1.3, 0.01, 5), d,
                             truth_to_map);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_NEAR(c->truth_x_m, 10.0, 1e-12);
  EXPECT_NEAR(c->truth_y_m, 1.0, 1e-12);
  EXPECT_NEAR(c->error_m, 0.3, 1e-12);
  EXPECT_NEAR(c->radius95_m, std::sqrt(5.991464547107979 * 0.01), 1e-12);
  EXPECT_FALSE(c->inside());  // 0.3 m beyond the 0.245 m radius.
}

TEST(DemoInventoryTest, UnknownTagIsNotFound) {
  io::Dataset d;
  auto c = CheckAgainstTruth("where", Entry("300000000000000000000001", 0, 0, 0.01, 1), d,
                             slam::Pose2());
  EXPECT_EQ(c.status().code(), StatusCode::kNotFound);
}

TEST(DemoInventoryTest, PicksTheMostReadTagsThenTheMedianAndComparesTheWholeMap) {
  const std::filesystem::path csv =
      std::filesystem::path(::testing::TempDir()) / "demo_inventory_test_tags.csv";
  {
    std::ofstream f(csv);
    f << "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes\n";
    for (int i = 0; i < 9; ++i)
      f << "30000000000000000000000" << i << ',' << i << ",0,0.01,0,0.01," << (i + 1) * 10
        << ",100,r1,1\n";
  }
  auto entries = ReadTagMap(csv);
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  ASSERT_EQ(entries->size(), 9u);
  const auto picked = PickDemoTags(*entries, 2, 1);
  ASSERT_EQ(picked.size(), 3u);
  EXPECT_EQ(picked[0].n_reads, 90u);
  EXPECT_EQ(picked[1].n_reads, 80u);
  EXPECT_EQ(picked[2].n_reads, 50u);  // The median of nine, by reads.

  io::Dataset d;
  for (int i = 0; i < 9; ++i)  // Truth 0.1 m off for all but the last two, 1 m off for those.
    d.tag_truth.push_back({*slam::Epc::Parse("30000000000000000000000" + std::to_string(i)),
                           static_cast<double>(i), i < 7 ? 0.1 : 1.0});
  // Inside the 95 % ellipse (radius sqrt(5.991 * 0.01) = 0.245 m here): the seven 0.1 m off.
  const method::TagErrorMetrics stats = CompareTagMap(*entries, d, slam::Pose2());
  EXPECT_EQ(stats.num_compared, 9u);
  EXPECT_NEAR(stats.mean_m, (7 * 0.1 + 2 * 1.0) / 9, 1e-9);
  EXPECT_NEAR(stats.median_m, 0.1, 1e-9);
  EXPECT_NEAR(stats.inside_95, 7.0 / 9.0, 1e-12);
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace tagfleet::tools
