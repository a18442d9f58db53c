#include "method/dataset_runs.h"

#include <gtest/gtest.h>

#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

TEST(TrainingRunsTest, PosesAtEveryInquiryStamp) {
  const io::Dataset data = testing::Simulated("corridor", 3, 20.0, 2);
  StatusOr<TrainingRuns> runs = TrainingRunsFromDataset(data);
  ASSERT_TRUE(runs.ok()) << runs.status().ToString();
  ASSERT_EQ(runs->runs.size(), 2u);
  size_t inquiries = 0;
  for (const slam::TrainingRun& run : runs->runs) {
    ASSERT_EQ(run.inquiries.size(), run.odometry.size());
    ASSERT_EQ(run.inquiries.size(), run.truth.size());
    const slam::Trajectory truth = data.GroundTruthOf(run.robot);
    for (size_t i = 0; i < run.inquiries.size(); ++i) {
      EXPECT_EQ(run.inquiries[i].robot, run.robot);
      EXPECT_TRUE(slam::ApproxEqual(run.truth[i], truth.At(run.inquiries[i].stamp_s)));
    }
    inquiries += run.inquiries.size();
  }
  EXPECT_EQ(inquiries + runs->skipped_inquiries, data.inquiries.size());
}

TEST(TrainingRunsTest, NeedsGroundTruth) {
  io::Dataset data = testing::Simulated("corridor", 3, 10.0);
  data.ground_truth.clear();
  StatusOr<TrainingRuns> runs = TrainingRunsFromDataset(data);
  ASSERT_FALSE(runs.ok());
  EXPECT_NE(runs.status().message().find("ground truth"), std::string::npos);
}

// The feed interleaves robots by stamp, so a fingerprint is compared with every robot's earlier
// ones: each robot's nodes appear, and the progress reaches the total.
TEST(FeedDatasetTest, EveryInquiryBecomesANodeAndProgressReachesTheEnd) {
  const io::Dataset data = testing::Simulated("supermarket", 2, 30.0, 3);
  slam::SimilarityCalibration calibration =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}}).models.at(0).calibration;
  auto pipeline = slam::MappingPipeline::Create(slam::PipelineOptions{}, calibration,
                                                data.antenna_names.size());
  ASSERT_TRUE(pipeline.ok());
  size_t last = 0, total = 0;
  FeedCpuTimes cpu;
  ASSERT_TRUE(FeedDataset(
                  data, **pipeline,
                  [&](size_t d, size_t t) {
                    EXPECT_GE(d, last);
                    last = d;
                    total = t;
                  },
                  &cpu)
                  .ok());
  // At most one CPU time per query, none negative.
  EXPECT_LE(cpu.query_cpu_s.size(), static_cast<size_t>((*pipeline)->stats().combined));
  EXPECT_GT(cpu.query_cpu_s.size(), 0u);
  for (double t : cpu.query_cpu_s) EXPECT_GE(t, 0.0);
  EXPECT_EQ(last, total);
  EXPECT_EQ(total, data.odometry.size() + data.inquiries.size());
  size_t nodes = 0;
  for (const std::string& robot : data.Robots()) {
    const auto est = (*pipeline)->Estimates(robot);
    EXPECT_EQ(est.size(), data.InquiriesOf(robot).size()) << robot;
    nodes += est.size();
  }
  EXPECT_EQ(nodes, data.inquiries.size());
}

TEST(FeedDatasetTest, AntennaCountMismatchIsAClearError) {
  const io::Dataset data = testing::Simulated("supermarket", 2, 10.0);
  slam::SimilarityCalibration calibration =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}}).models.at(0).calibration;
  auto pipeline = slam::MappingPipeline::Create(slam::PipelineOptions{}, calibration, 3);
  ASSERT_TRUE(pipeline.ok());
  const Status s = FeedDataset(data, **pipeline);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("antennas"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace tagfleet::method
