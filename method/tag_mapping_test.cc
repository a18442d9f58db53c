#include "method/tag_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/text_file.h"
#include "method/site_plan_reader.h"
#include "sim/simulator.h"

namespace tagfleet::method {
namespace {

io::Dataset Simulate(const std::string& scenario, uint64_t seed, double length_m) {
  sim::SimulationOptions o;
  o.scenario = scenario;
  o.seed = seed;
  o.length_m = length_m;
  auto r = sim::Simulate(o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return std::move(r).value().dataset;
}

TEST(TagMappingRunTest, TrainedModelMapsSupermarketTagsAlongGroundTruth) {
  const io::Dataset training = Simulate("corridor", 1, 80.0);
  auto model = TrainDetectionModel(training);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_EQ(model->num_antennas(), 2);
  EXPECT_GT(model->ReachM(), 1.0);

  const io::Dataset run = Simulate("supermarket", 3, 40.0);
  std::map<std::string, slam::Trajectory> gt;
  for (const auto& r : run.Robots()) gt[r] = run.GroundTruthOf(r);
  auto rows = MapTags(run, gt, *model);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_FALSE(rows->empty());
  const TagErrorMetrics m = EvaluateTags(*rows, run);
  EXPECT_EQ(m.num_compared, rows->size());
  // A regression guard, not the accuracy target: along the true trajectory the median tag lies
  // well inside the read range of where it was seen. (The mean and the ellipse coverage are
  // still short of the targets; see docs/tag-mapping.md.)
  EXPECT_LT(m.median_m, 2.0) << "mean " << m.mean_m << " inside " << m.inside_95;
  for (const auto& r : *rows) EXPECT_GT(r.n_reads, 0);
}

TEST(TagMappingRunTest, TrainingNeedsGroundTruthAndTags) {
  io::Dataset d = Simulate("corridor", 2, 20.0);
  d.tag_truth.clear();
  EXPECT_EQ(TrainDetectionModel(d).status().code(), StatusCode::kInvalidArgument);
  d.ground_truth.clear();
  EXPECT_EQ(TrainDetectionModel(d).status().code(), StatusCode::kInvalidArgument);
}

TEST(TagMappingRunTest, JointAlignmentUndoesARigidMotion) {
  const io::Dataset run = Simulate("supermarket", 4, 40.0);
  const slam::Pose2 motion(3.0, -2.0, 0.7);
  std::map<std::string, slam::Trajectory> moved;
  for (const auto& r : run.Robots()) {
    slam::Trajectory t = run.GroundTruthOf(r);
    for (auto& p : t.poses) p = motion * p;
    moved[r] = t;
  }
  const auto align = JointAlignment(run, moved);
  ASSERT_TRUE(align.has_value());
  EXPECT_TRUE(slam::ApproxEqual(*align, motion.Inverse(), 1e-6, 1e-6));
}

TEST(TagMappingRunTest, SitePlanOfALayoutLeavesOutWalls) {
  const slam::SitePlan plan = SitePlanOf({{"wall", -1, -1, 0, 10}, {"shelf", 1, 1, 2, 5}});
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.DistanceM({-0.5, 3.0}, 5.0), 1.5);
}

TEST(TagMappingRunTest, SitePlanOfTheSupermarketHoldsItsTags) {
  const io::Dataset run = Simulate("supermarket", 5, 20.0);
  const slam::SitePlan plan = SitePlanOf(run.layout);
  ASSERT_FALSE(plan.empty());
  // The simulator sticks tags just in front of the shelf faces.
  for (const io::TagTruth& t : run.tag_truth) ASSERT_LT(plan.DistanceM({t.x_m, t.y_m}, 1.0), 0.1);
}

TEST(TagMappingRunTest, ReadSitePlanNamesTheFileAndLine) {
  const std::filesystem::path dir = ::testing::TempDir();
  const std::filesystem::path bad = dir / "tagfleet_bad_layout.csv";
  ASSERT_TRUE(io::WriteTextFileAtomically(bad, "kind,x0,y0,x1,y1\nshelf,0,0,1,nope\n").ok());
  const StatusOr<slam::SitePlan> r = ReadSitePlan(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("tagfleet_bad_layout.csv:2"), std::string::npos)
      << r.status().message();
  const std::filesystem::path walls = dir / "tagfleet_walls_layout.csv";
  ASSERT_TRUE(io::WriteTextFileAtomically(walls, "kind,x0,y0,x1,y1\nwall,0,0,1,1\n").ok());
  EXPECT_EQ(ReadSitePlan(walls).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(ReadSitePlan(dir / "tagfleet_no_such_layout.csv").ok());
}

}  // namespace
}  // namespace tagfleet::method
