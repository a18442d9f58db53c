#include "method/tag_mapping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/text_file.h"
#include "method/site_plan_reader.h"
#include "sim/simulator.h"
#include "slam/tagmap/covariance_scale.h"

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

TEST(TagMappingRunTest, CovarianceScaleComesFromLeftOutSegmentsOfTheTrainingDrive) {
  const io::Dataset training = Simulate("supermarket", 5, 60.0);
  auto fit = DeriveCovarianceScale(training, {}, {}, 20.0);
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  EXPECT_EQ(fit->segments, 3);
  EXPECT_GE(fit->tags, kMinCovarianceScaleTags);
  EXPECT_GT(fit->scale, slam::kMinCovarianceScale);
  EXPECT_LT(fit->scale, slam::kMaxCovarianceScale);
  EXPECT_GE(fit->inside_unscaled, 0.0);
  EXPECT_LE(fit->inside_unscaled, 1.0);
}

TEST(TagMappingRunTest, WithoutAScaleToDeriveTheModelKeepsNoneAndTheDefaultApplies) {
  const io::Dataset training = Simulate("supermarket", 5, 60.0);
  CovarianceScaleFit fit;
  Status why;
  // Shorter than two segments: the model is trained, its scale is not derived.
  auto model = TrainDetectionModelAndScale(training, {}, &fit, &why);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_FALSE(why.ok());
  EXPECT_EQ(model->covariance_scale(), 0.0);
  EXPECT_EQ(slam::CovarianceScale({}, *model), slam::kDefaultCovarianceScale);
  EXPECT_NE(DescribeCovarianceScale({}, *model).find("default"), std::string::npos);
  model->set_covariance_scale(0.8);
  EXPECT_EQ(slam::CovarianceScale({}, *model), 0.8);
  slam::TagPosteriorOptions explicit_scale;
  explicit_scale.covariance_scale = 1.0;
  EXPECT_EQ(slam::CovarianceScale(explicit_scale, *model), 1.0);
  io::Dataset no_tags = training;
  no_tags.tag_truth.clear();
  EXPECT_EQ(DeriveCovarianceScale(no_tags, {}, {}, 20.0).status().code(),
            StatusCode::kInvalidArgument);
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

TEST(TagMappingRunTest, KeptClosureEndsComeFromLoopClosuresCsv) {
  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "tagfleet_loop_closures.csv";
  ASSERT_TRUE(io::WriteTextFileAtomically(
                  file,
                  "query_robot,query_t,match_robot,match_t,similarity,bin,true_distance_m,heading,"
                  "status\n"
                  "r1,20.5,r1,3.25,0.8,8,0.2,same,kept\n"
                  "r1,30,r2,4,0.7,7,,mirrored,dropped: too far\n"
                  "r2,40,r1,10,0.9,9,,same,kept\n")
                  .ok());
  auto ends = ReadKeptClosureEnds(file);
  ASSERT_TRUE(ends.ok()) << ends.status().ToString();
  ASSERT_EQ(ends->size(), 4u);
  EXPECT_EQ((*ends)[0].robot, "r1");
  EXPECT_EQ((*ends)[0].stamp_s, 20.5);
  EXPECT_EQ((*ends)[1].stamp_s, 3.25);
  EXPECT_EQ((*ends)[2].robot, "r2");
  EXPECT_EQ((*ends)[3].stamp_s, 10.0);
  EXPECT_FALSE(ReadKeptClosureEnds(std::filesystem::path(::testing::TempDir()) / "nope.csv").ok());
}

TEST(TagMappingRunTest, TrajectoryUncertaintyWidensEveryTagAndUnplacedTagsAreTheBadOnes) {
  const io::Dataset training = Simulate("corridor", 1, 80.0);
  slam::DetectionModelOptions fit;
  fit.fit_outlier_rate = true;
  auto model = TrainDetectionModel(training, fit);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_GT(model->outlier_rate(), 0.0);
  EXPECT_LT(model->outlier_rate(), 0.2);
  const io::Dataset run = Simulate("supermarket", 3, 40.0);
  std::map<std::string, slam::Trajectory> gt;
  for (const auto& r : run.Robots()) gt[r] = run.GroundTruthOf(r);
  auto exact = MapTags(run, gt, *model);
  TrajectoryUncertainty uncertainty;
  uncertainty.noise.position_var_per_m = 0.01;
  auto uncertain = MapTags(run, gt, *model, {}, nullptr, &uncertainty);
  ASSERT_TRUE(exact.ok() && uncertain.ok());
  ASSERT_EQ(exact->size(), uncertain->size());
  size_t unplaced = 0;
  for (size_t i = 0; i < exact->size(); ++i) {
    const io::TagMapRow& r = (*exact)[i];
    EXPECT_EQ(r.x_m, (*uncertain)[i].x_m);
    EXPECT_GT((*uncertain)[i].cov_xx_m2, r.cov_xx_m2);
    unplaced += r.state == slam::TagState::kUnplaced;
  }
  const TagErrorMetrics all = EvaluateTags(*exact, run);
  EXPECT_EQ(all.unplaced, unplaced);
  EXPECT_EQ(all.num_compared, exact->size());  // Unplaced tags count in the statistics.
  // The state separates the tags the reads place from those they do not (a 40 m run leaves
  // many tags read only from afar).
  std::vector<io::TagMapRow> placed, not_placed;
  for (const auto& r : *exact)
    (r.state == slam::TagState::kUnplaced ? not_placed : placed).push_back(r);
  ASSERT_FALSE(placed.empty());
  ASSERT_FALSE(not_placed.empty());
  const TagErrorMetrics p = EvaluateTags(placed, run), q = EvaluateTags(not_placed, run);
  EXPECT_LT(p.mean_m, 0.5 * q.mean_m);
  EXPECT_LT(p.mean_radius95_m, q.mean_radius95_m);
}

}  // namespace
}  // namespace tagfleet::method
