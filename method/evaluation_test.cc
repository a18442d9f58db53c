#include "method/evaluation.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "io/calibration_file.h"
#include "io/dataset_test_util.h"
#include "io/pose_csv.h"
#include "method/evaluation_output.h"
#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

using io::testing::ReadFile;
using io::testing::ScopedTempDir;
using io::testing::WriteFile;

// A dataset folder written by hand, not by the simulator: three robots named "north", "east",
// "west" drive the same 8 m x 4 m rectangle (from different starting points, 1.6 laps each)
// past posts with tags, read by three antennas named "front", "rear" and "side". Counts fall
// with distance and vary by a deterministic hash; odometry over-reads every turn by 2 %.
class HandWrittenFleet {
 public:
  static constexpr double kPerimeter = 24.0;

  static slam::Pose2 PathPose(double s) {
    s = std::fmod(s, kPerimeter);
    if (s < 8.0) return {s, 0.0, 0.0};
    if (s < 12.0) return {8.0, s - 8.0, M_PI / 2};
    if (s < 20.0) return {8.0 - (s - 12.0), 4.0, M_PI};
    return {0.0, 4.0 - (s - 20.0), -M_PI / 2};
  }

  // Writes the folder; with `ground_truth` false, ground_truth.csv is left out.
  static void Write(const std::filesystem::path& dir, bool ground_truth) {
    std::vector<Eigen::Vector2d> tags;
    for (double s = 0.0; s < kPerimeter; s += 0.5) {
      const slam::Pose2 p = PathPose(s);
      tags.push_back(p.TransformPoint({0.0, 1.0}));
      tags.push_back(p.TransformPoint({0.0, -1.0}));
    }
    std::string odometry = "robot,t,x,y,theta\n", truth = odometry, rfid;
    const std::vector<std::pair<std::string, double>> robots = {
        {"north", 0.0}, {"east", 8.0}, {"west", 16.0}};
    for (size_t r = 0; r < robots.size(); ++r) {
      const double v = 0.4, laps = 1.6;
      slam::Pose2 odo;
      slam::Pose2 prev = PathPose(robots[r].second);
      int step = 0;
      for (double t = 0.0; v * t <= laps * kPerimeter; t += 0.05, ++step) {
        const slam::Pose2 now = PathPose(robots[r].second + v * t);
        slam::Pose2 inc = prev.Between(now);
        inc.theta_rad = slam::WrapAngle(inc.theta_rad) * 1.02;
        odo = odo * inc;
        prev = now;
        if (step % 2 == 0) {
          odometry += fmt::format("{},{:.2f},{},{},{}\n", robots[r].first, t, odo.x_m, odo.y_m,
                                  odo.theta_rad);
          truth += fmt::format("{},{:.2f},{},{},{}\n", robots[r].first, t, now.x_m, now.y_m,
                               now.theta_rad);
        }
        if (step % 5 != 2) continue;  // An inquiry every 0.25 s, between odometry samples.
        std::string reads[3];
        for (size_t k = 0; k < tags.size(); ++k) {
          const Eigen::Vector2d local = now.Inverse().TransformPoint(tags[k]);
          const double d = local.norm();
          if (d > 3.0) continue;
          const double bearing = std::abs(std::atan2(local.y(), local.x()));
          const int antenna = bearing < M_PI / 3 ? 0 : bearing > 2 * M_PI / 3 ? 1 : 2;
          const uint64_t h = (k * 2654435761u) ^ (static_cast<uint64_t>(step) * 40503u) ^ (r << 20);
          const double jitter = static_cast<double>(h % 1000) / 1000.0;
          const int count = static_cast<int>(std::floor(6.0 * std::exp(-d * d / 2.0) + jitter));
          if (count <= 0) continue;
          std::string& out = reads[antenna];
          out +=
              fmt::format("{}\"E2000000000000000000{:04X}\":{}", out.empty() ? "" : ",", k, count);
        }
        rfid += fmt::format(
            "{{\"robot\":\"{}\",\"t\":{:.3f},\"reads\":{{\"front\":{{{}}},\"rear\":{{{}}},"
            "\"side\":{{{}}}}}}}\n",
            robots[r].first, t, reads[0], reads[1], reads[2]);
      }
    }
    WriteFile(dir / "odometry.csv", odometry);
    WriteFile(dir / "rfid.jsonl", rfid);
    if (ground_truth) WriteFile(dir / "ground_truth.csv", truth);
  }
};

MethodConfig SeqAt1m() {
  MethodConfig c;
  c.measure = slam::SimilarityMeasure::kSeq;
  c.theta_d_m = 1.0;
  c.theta_s = 0.6;
  c.loop_closure_loss = {};  // The paper's least squares.
  return c;
}

size_t CountLines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// calibrate -> file -> evaluate -> files, on small simulated data: everything the outputs say
// must agree with each other.
TEST(EvaluateTest, CalibrateThenEvaluateEndToEnd) {
  ScopedTempDir tmp;
  const io::CalibrationSet trained =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}});
  ASSERT_TRUE(io::WriteCalibrationFile(trained, tmp.path() / "c.calib").ok());
  StatusOr<io::CalibrationSet> calib = io::ReadCalibrationFile(tmp.path() / "c.calib");
  ASSERT_TRUE(calib.ok());
  const io::Dataset data = testing::Simulated("supermarket", 4, 60.0);

  size_t feed_calls = 0;
  EvaluateProgress progress;
  progress.feed = [&](size_t done, size_t total) {
    EXPECT_LE(done, total);
    ++feed_calls;
  };
  StatusOr<EvaluationResult> r = Evaluate(data, *calib, SeqAt1m(), progress);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(feed_calls, 0u);
  ASSERT_EQ(r->robots.size(), 1u);
  EXPECT_EQ(r->nodes, data.inquiries.size());
  EXPECT_EQ(r->frames, 1u);
  EXPECT_TRUE(r->scores.has_ground_truth);
  EXPECT_EQ(r->scores.estimate.pooled.num_nodes, r->nodes);
  EXPECT_GT(r->scores.odometry.pooled.mean_m, 0.0);
  EXPECT_EQ(r->closures.size(), static_cast<size_t>(r->stats.loop_closures));
  EXPECT_EQ(r->stats.detection_seconds.size(), static_cast<size_t>(r->stats.combined));
  EXPECT_LE(r->timings.detection_median_s, r->timings.detection_p99_s);
  EXPECT_LE(r->timings.detection_p99_s, r->timings.detection_max_s);
  for (const ClosureReport& c : r->closures) {
    EXPECT_GE(c.similarity, 0.6);
    EXPECT_LT(c.match_stamp_s, c.query_stamp_s);
    ASSERT_TRUE(c.true_distance_m.has_value());
    EXPECT_GE(*c.true_distance_m, 0.0);
  }

  const std::filesystem::path out = tmp.path() / "out";
  ASSERT_TRUE(WriteEvaluation(*r, {"sm", "c.calib", data.antenna_names}, out).ok());
  StatusOr<std::vector<slam::StampedPose>> est = io::ReadPoseCsvFile(out / kEstimatedFile);
  ASSERT_TRUE(est.ok()) << est.status().ToString();
  EXPECT_EQ(est->size(), r->nodes);
  EXPECT_EQ(CountLines(ReadFile(out / kLoopClosuresFile)), r->closures.size() + 1);
  const nlohmann::json m = nlohmann::json::parse(ReadFile(out / kMetricsFile));
  EXPECT_EQ(m["constraints"].get<size_t>(), r->closures.size());
  EXPECT_EQ(m["config"]["measure"], "seq");
  EXPECT_DOUBLE_EQ(m["estimate"]["mean_m"].get<double>(), r->scores.estimate.pooled.mean_m);
  EXPECT_DOUBLE_EQ(m["odometry"]["mean_m"].get<double>(), r->scores.odometry.pooled.mean_m);
  EXPECT_TRUE(m["estimate"]["joint"].is_null());  // One robot: nothing to join.
  EXPECT_TRUE(m["timings"].contains("detection_median_ms"));
  EXPECT_TRUE(m["timings"].contains("optimization_s"));
  if (!r->closures.empty()) {
    EXPECT_DOUBLE_EQ(m["mean_constraint_error_m"].get<double>(),
                     *r->scores.mean_constraint_error_m());
  }
}

TEST(EvaluateTest, MissingModelNamesWhatTheFileHolds) {
  const io::CalibrationSet calib =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}});
  const io::Dataset data = testing::Simulated("supermarket", 1, 20.0);
  MethodConfig c = SeqAt1m();
  c.measure = slam::SimilarityMeasure::kTerm;
  c.theta_d_m = 2.0;
  StatusOr<EvaluationResult> r = Evaluate(data, calib, c);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  const std::string& msg = r.status().message();
  EXPECT_NE(msg.find("no model for measure term at theta_D 2 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("seq@1m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tagfleet calibrate --measure term --theta-d 2"), std::string::npos) << msg;
}

TEST(EvaluateTest, DatasetWithoutGroundTruthRunsButReportsNoResiduals) {
  const io::CalibrationSet calib =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}});
  io::Dataset data = testing::Simulated("supermarket", 5, 60.0);
  data.ground_truth.clear();
  StatusOr<EvaluationResult> r = Evaluate(data, calib, SeqAt1m());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->scores.has_ground_truth);
  EXPECT_FALSE(r->scores.mean_constraint_error_m().has_value());
  EXPECT_EQ(r->estimates.size(), 1u);
  for (const ClosureReport& c : r->closures) EXPECT_FALSE(c.true_distance_m.has_value());
  const nlohmann::json m = MetricsJson(*r, {"sm", "c", data.antenna_names});
  EXPECT_FALSE(m["has_ground_truth"].get<bool>());
  EXPECT_TRUE(m["odometry"].is_null());
  EXPECT_TRUE(m["estimate"].is_null());
  EXPECT_TRUE(m["mean_constraint_error_m"].is_null());
  const std::string csv = FormatLoopClosuresCsv(r->closures);
  EXPECT_EQ(CountLines(csv), r->closures.size() + 1);
  EXPECT_NE(FormatEvaluationSummary(*r).find("no ground truth"), std::string::npos);
}

// A folder we did not generate: three robots, antennas "front", "rear", "side". The models are
// calibrated on the same folder (it has ground truth), as a user with such a fleet would.
TEST(EvaluateTest, HandWrittenThreeRobotDatasetWithOtherAntennaNames) {
  ScopedTempDir tmp;
  HandWrittenFleet::Write(tmp.path(), /*ground_truth=*/true);
  StatusOr<io::Dataset> data = io::ReadDataset(tmp.path());
  ASSERT_TRUE(data.ok()) << data.status().ToString();
  EXPECT_EQ(data->antenna_names, (std::vector<std::string>{"front", "rear", "side"}));
  ASSERT_EQ(data->Robots().size(), 3u);

  CalibrateOptions options;
  options.fit.min_pairs_per_bin = 10;
  StatusOr<io::CalibrationSet> calib =
      CalibrateDataset(*data, {{slam::SimilarityMeasure::kSeq, 1.0}}, options);
  ASSERT_TRUE(calib.ok()) << calib.status().ToString();
  StatusOr<EvaluationResult> r = Evaluate(*data, *calib, SeqAt1m());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->robots, (std::vector<std::string>{"north", "east", "west"}));
  // The robots share one rectangle, so closures between robots put all three in one frame.
  std::set<std::pair<std::string, std::string>> pairs;
  for (const ClosureReport& c : r->closures)
    if (c.query_robot != c.match_robot) pairs.insert({c.query_robot, c.match_robot});
  EXPECT_FALSE(pairs.empty());
  EXPECT_EQ(r->frames, 1u);
  const nlohmann::json m = MetricsJson(*r, {"hand", "c", data->antenna_names});
  EXPECT_TRUE(m["robots_in_one_frame"].get<bool>());
  EXPECT_EQ(m["antennas"].size(), 3u);
  EXPECT_EQ(m["estimate"]["per_robot"].size(), 3u);
  EXPECT_FALSE(m["estimate"]["joint"].is_null());
  EXPECT_TRUE(std::isfinite(r->scores.estimate.joint.mean_m));

  // Without ground truth the folder still runs; calibration refuses it with a clear message.
  ScopedTempDir bare;
  HandWrittenFleet::Write(bare.path(), /*ground_truth=*/false);
  StatusOr<io::Dataset> no_truth = io::ReadDataset(bare.path());
  ASSERT_TRUE(no_truth.ok());
  EXPECT_TRUE(Evaluate(*no_truth, *calib, SeqAt1m()).ok());
  StatusOr<io::CalibrationSet> refused =
      CalibrateDataset(*no_truth, {{slam::SimilarityMeasure::kSeq, 1.0}}, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("no ground truth"), std::string::npos);
}

// --start-pose as the mapper has it: priors on the named robots' first nodes, so the estimate is
// in their frame (here the truth's) without any alignment.
TEST(EvaluateTest, StartPosesPutTheEstimateInTheirFrame) {
  ScopedTempDir tmp;
  HandWrittenFleet::Write(tmp.path(), /*ground_truth=*/true);
  StatusOr<io::Dataset> data = io::ReadDataset(tmp.path());
  ASSERT_TRUE(data.ok()) << data.status().ToString();
  CalibrateOptions options;
  options.fit.min_pairs_per_bin = 10;
  StatusOr<io::CalibrationSet> calib =
      CalibrateDataset(*data, {{slam::SimilarityMeasure::kSeq, 1.0}}, options);
  ASSERT_TRUE(calib.ok()) << calib.status().ToString();
  StartPriors start;
  for (const std::string robot : {"north", "east"}) {
    const slam::Trajectory odometry = data->OdometryOf(robot);
    start.poses.push_back({robot, data->GroundTruthOf(robot).At(odometry.stamps_s.front())});
  }
  StatusOr<EvaluationResult> r = Evaluate(*data, *calib, SeqAt1m(), {}, {}, start);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->estimates.size(), 3u);
  for (const slam::RobotTrajectory& e : r->estimates) {
    const slam::Trajectory truth = data->GroundTruthOf(e.robot);
    const slam::Pose2 first = e.trajectory.poses.front();
    const slam::Pose2 true_first = truth.At(e.trajectory.stamps_s.front());
    // The third robot, "west", is in the frame through its closures with the other two.
    EXPECT_LT(std::hypot(first.x_m - true_first.x_m, first.y_m - true_first.y_m), 0.3) << e.robot;
  }
  const nlohmann::json m = MetricsJson(*r, {"hand", "c", data->antenna_names});
  ASSERT_EQ(m["start_poses"].size(), 2u);
  EXPECT_EQ(m["start_poses"][0]["robot"], "north");

  StartPriors stranger;
  stranger.poses = {{"south", slam::Pose2()}};
  StatusOr<EvaluationResult> refused = Evaluate(*data, *calib, SeqAt1m(), {}, {}, stranger);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("has no robot 'south'"), std::string::npos)
      << refused.status().message();
}

TEST(MedianTest, OddEvenAndEmpty) {
  EXPECT_EQ(Median({}), 0.0);
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Max(std::vector<double>{1.0, 5.0, 2.0}), 5.0);
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(Quantile(hundred, 0.99), 99.0);
  EXPECT_EQ(Quantile(hundred, 1.0), 100.0);
  EXPECT_EQ(Quantile(hundred, 0.0), 1.0);
  EXPECT_EQ(Quantile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace tagfleet::method
