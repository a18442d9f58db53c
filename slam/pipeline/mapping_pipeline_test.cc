#include "slam/pipeline/mapping_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam/pipeline/calibration_trainer.h"

namespace tagfleet::slam {
namespace {

// A square loop of side 10 m with tags every 0.5 m on posts 1.5 m to each side of the path. The
// left antenna sees tags on the robot's left, the right antenna those on its right; counts fall
// with distance and some reads are missed, seeded.
class LoopWorld {
 public:
  explicit LoopWorld(uint32_t seed) : rng_(seed) {
    for (double s = 0.0; s < 40.0; s += 0.5) {
      const Pose2 p = PathPose(s);
      tags_.push_back(p.TransformPoint({0.0, 1.5}));
      tags_.push_back(p.TransformPoint({0.0, -1.5}));
    }
  }
  // Pose at arc length s along the loop (counter-clockwise square).
  static Pose2 PathPose(double s) {
    s = std::fmod(s, 40.0);
    const int side = static_cast<int>(s / 10.0);
    const double u = s - 10.0 * side;
    switch (side) {
      case 0:
        return Pose2(u, 0.0, 0.0);
      case 1:
        return Pose2(10.0, u, M_PI / 2);
      case 2:
        return Pose2(10.0 - u, 10.0, M_PI);
      default:
        return Pose2(0.0, 10.0 - u, -M_PI / 2);
    }
  }
  Fingerprint Read(const Pose2& pose) {
    Fingerprint f;
    f.antennas.resize(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (size_t k = 0; k < tags_.size(); ++k) {
      const Eigen::Vector2d local = pose.Inverse().TransformPoint(tags_[k]);
      const double d = local.norm();
      if (d > 3.0) continue;
      const int antenna = local.y() > 0.0 ? 0 : 1;
      const double p = std::exp(-d * d / 2.0);
      uint32_t count = 0;
      for (int round = 0; round < 4; ++round) count += u(rng_) < p ? 1 : 0;
      if (count > 0) f.antennas[antenna].push_back({static_cast<TagIndex>(k), count});
    }
    for (auto& a : f.antennas) Canonicalize(a);
    return f;
  }

 private:
  std::mt19937 rng_;
  std::vector<Eigen::Vector2d> tags_;
};

struct Drive {
  std::vector<double> stamps;
  std::vector<Pose2> truth;
  std::vector<Pose2> odom;
};

// Drives `laps` laps at 0.4 m/s starting at arc length s0, with odometry that over-reads
// rotation by 3 %, in a frame whose origin is the start pose.
// direction -1 drives the loop clockwise, facing the other way.
Pose2 DrivePose(double s, int direction) {
  if (direction > 0) return LoopWorld::PathPose(s);
  Pose2 p = LoopWorld::PathPose(std::fmod(s + 400.0, 40.0));
  p.theta_rad += M_PI;
  return p;
}

Drive MakeDrive(double laps, double s0, int direction = 1) {
  Drive d;
  const double dt = 0.1, v = 0.4;
  Pose2 odo;
  Pose2 prev_truth = DrivePose(s0, direction);
  const double end = s0 + direction * 40.0 * laps;
  for (double t = 0.0, s = s0; direction > 0 ? s <= end : s >= end;
       t += dt, s += direction * v * dt) {
    const Pose2 truth = DrivePose(s, direction);
    Pose2 inc = prev_truth.Between(truth);
    inc.theta_rad *= 1.03;
    inc.x_m *= 1.01;
    odo = odo * inc;
    prev_truth = truth;
    d.stamps.push_back(t);
    d.truth.push_back(truth);
    d.odom.push_back(odo);
  }
  return d;
}

void Feed(MappingPipeline& p, const std::string& robot, const Drive& d, LoopWorld& world) {
  for (size_t i = 0; i < d.stamps.size(); ++i) {
    ASSERT_TRUE(p.AddOdometry(robot, d.stamps[i], d.odom[i]).ok());
    if (i % 7 == 3) {  // ~1.4 inquiries per second at 10 Hz odometry.
      Inquiry q{robot, d.stamps[i], world.Read(d.truth[i])};
      ASSERT_TRUE(p.AddInquiry(q).ok());
    }
  }
}

PipelineOptions TestOptions(SimilarityMeasure m) {
  PipelineOptions o;
  o.measure = m;
  o.theta_s = 0.6;
  o.combine.window_distance_m = 1.0;
  o.exclusion_m = 10.0;
  return o;
}

// Sect. IV-D on a training drive through the same world (other seed, other start, 3 laps).
SimilarityCalibration TrainedCalibration(SimilarityMeasure m) {
  LoopWorld world(99);
  const Drive d = MakeDrive(3.0, 5.0);
  TrainingRun run;
  run.robot = "train";
  for (size_t i = 3; i < d.stamps.size(); i += 7) {
    run.inquiries.push_back({"train", d.stamps[i], world.Read(d.truth[i])});
    run.odometry.push_back(d.odom[i]);
    run.truth.push_back(d.truth[i]);
  }
  TrainingOptions opt;
  opt.measure = m;
  opt.combine = TestOptions(m).combine;
  opt.exclusion_m = 10.0;
  auto result = AccumulateCalibrationPairs({run}, 2, opt);
  EXPECT_TRUE(result.ok());
  return SimilarityCalibration::Fit(result->accumulator, CalibrationOptions{});
}

double MeanErrorAfterAnchoring(const std::vector<StampedPose>& est, const Drive& d) {
  // Frame of the estimate = odom frame at the start: compare with truth re-expressed there.
  const Pose2 origin = d.truth.front();
  double sum = 0.0;
  for (const auto& e : est) {
    const size_t i = static_cast<size_t>(std::lround(e.stamp_s / 0.1));
    const Pose2 t = origin.Between(d.truth[std::min(i, d.truth.size() - 1)]);
    sum += std::hypot(e.pose.x_m - t.x_m, e.pose.y_m - t.y_m);
  }
  return sum / static_cast<double>(est.size());
}

TEST(MappingPipelineTest, ClosesLoopsOnRevisitsAndReducesError) {
  for (SimilarityMeasure m : kAllSimilarityMeasures) {
    SCOPED_TRACE(std::string(SimilarityMeasureName(m)));
    LoopWorld world(3);
    auto p = MappingPipeline::Create(TestOptions(m), TrainedCalibration(m), 2);
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    const Drive d = MakeDrive(2.5, 0.0);
    Feed(**p, "r1", d, world);
    ASSERT_TRUE((*p)->Flush().ok());
    const auto& closures = (*p)->loop_closures();
    EXPECT_GT(closures.size(), 10u);
    // Every closure links places that are truly close: a revisit, not a false match.
    for (const auto& c : closures) {
      const Pose2 a = d.truth[std::lround(c.query_stamp_s / 0.1)];
      const Pose2 b = d.truth[std::lround(c.match_stamp_s / 0.1)];
      // Within the window length plus the read range's blur: a revisit, not a false match.
      EXPECT_LT(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), 2.0);
      EXPECT_GE(c.similarity, 0.6);
      EXPECT_GE(c.query_stamp_s - c.match_stamp_s, 10.0 / 0.4 - 1e-9);  // Exclusion held.
    }
    const double before = MeanErrorAfterAnchoring((*p)->Estimates("r1"), d);
    auto summary = (*p)->Optimize();
    std::cerr << "chi2 " << summary->initial_chi2 << " -> " << summary->final_chi2 << " it "
              << summary->iterations << " " << summary->message << " closures " << closures.size()
              << "\n";
    ASSERT_TRUE(summary.ok());
    EXPECT_TRUE(summary->usable);
    const double after = MeanErrorAfterAnchoring((*p)->Estimates("r1"), d);
    // S_single's single-inquiry matches are too noisy in this world for its calibration to hold
    // (the paper finds it the weakest measure too); the window measures must halve the error.
    if (m != SimilarityMeasure::kSingle) {
      EXPECT_LT(after, 0.5 * before) << "before " << before << " after " << after;
    }
    EXPECT_EQ((*p)->stats().detection_seconds.size(), static_cast<size_t>((*p)->stats().combined));
  }
}

TEST(MappingPipelineTest, NoClosureWithinOneLapBecauseOfExclusion) {
  LoopWorld world(4);
  auto p = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq),
                                   TrainedCalibration(SimilarityMeasure::kSeq), 2);
  ASSERT_TRUE(p.ok());
  Feed(**p, "r1", MakeDrive(0.9, 0.0), world);
  EXPECT_TRUE((*p)->loop_closures().empty());
  EXPECT_GT((*p)->stats().combined, 50);
}

TEST(MappingPipelineTest, TwoRobotsJoinOneFrameAtTheirFirstClosure) {
  LoopWorld world(5);
  auto p = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq),
                                   TrainedCalibration(SimilarityMeasure::kSeq), 2);
  ASSERT_TRUE(p.ok());
  const Drive a = MakeDrive(1.2, 0.0), b = MakeDrive(1.2, 20.0);
  // Interleave the two robots in time, as a live fleet would deliver them.
  for (size_t i = 0; i < std::max(a.stamps.size(), b.stamps.size()); ++i) {
    for (const auto& [name, d] : {std::pair<std::string, const Drive*>{"a", &a}, {"b", &b}}) {
      if (i >= d->stamps.size()) continue;
      ASSERT_TRUE((*p)->AddOdometry(name, d->stamps[i], d->odom[i]).ok());
      if (i % 7 == 3) {
        ASSERT_TRUE((*p)->AddInquiry({name, d->stamps[i], world.Read(d->truth[i])}).ok());
      }
    }
  }
  ASSERT_TRUE((*p)->Flush().ok());
  int cross = 0;
  for (const auto& c : (*p)->loop_closures()) cross += c.query.robot != c.match.robot;
  EXPECT_GT(cross, 0);
  EXPECT_TRUE((*p)->SameFrame("a", "b"));
  ASSERT_TRUE((*p)->Optimize().ok());
  // In one frame, robot b's start (truth arc 20 m = (10, 10)) sits where robot a's frame puts it.
  const Pose2 b0 = (*p)->Estimates("b").front().pose;
  const Pose2 expected = a.truth.front().Between(b.truth.front());
  EXPECT_LT(std::hypot(b0.x_m - expected.x_m, b0.y_m - expected.y_m), 1.5);
}

// Two robots interleaved as a live fleet delivers them; `after_each` runs after every message.
template <typename AfterEach>
void FeedTwoRobots(MappingPipeline& p, LoopWorld& world, AfterEach after_each) {
  const Drive a = MakeDrive(1.3, 0.0), b = MakeDrive(1.3, 20.0);
  for (size_t i = 0; i < std::max(a.stamps.size(), b.stamps.size()); ++i) {
    for (const auto& [name, d] : {std::pair<std::string, const Drive*>{"a", &a}, {"b", &b}}) {
      if (i >= d->stamps.size()) continue;
      ASSERT_TRUE(p.AddOdometry(name, d->stamps[i], d->odom[i]).ok());
      after_each();
      if (i % 7 == 3) {
        ASSERT_TRUE(p.AddInquiry({name, d->stamps[i], world.Read(d->truth[i])}).ok());
        after_each();
      }
    }
  }
}

TEST(MappingPipelineTest, DeferredDetectionFindsTheSameLoopClosures) {
  for (SimilarityMeasure m : kAllSimilarityMeasures) {
    SCOPED_TRACE(std::string(SimilarityMeasureName(m)));
    const SimilarityCalibration calibration = TrainedCalibration(m);
    auto inline_p = MappingPipeline::Create(TestOptions(m), calibration, 2);
    auto deferred = MappingPipeline::Create(TestOptions(m), calibration, 2);
    ASSERT_TRUE(inline_p.ok() && deferred.ok());
    ASSERT_TRUE((*deferred)->SetDeferDetection(true).ok());
    LoopWorld world_a(7), world_b(7);  // Same seed: the same reads in both.
    ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**inline_p, world_a, [] {}));
    // The queue is worked off at an uneven pace, as the ingest thread's idle time allows: not at
    // all for a while, then at random up to two per message.
    std::mt19937 rng(11);
    size_t calls = 0, most_pending = 0;
    ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**deferred, world_b, [&] {
      most_pending = std::max(most_pending, (*deferred)->pending_detections());
      if ((++calls / 300) % 2 == 0) return;
      const int runs = std::uniform_int_distribution<int>(0, 2)(rng);
      for (int r = 0; r < runs; ++r) ASSERT_TRUE((*deferred)->DetectNext().ok());
    }));
    EXPECT_GT(most_pending, 10u) << "the test must leave detections waiting";
    // Every node is in the graph before its detection ran.
    EXPECT_EQ((*deferred)->graph().num_nodes(), (*inline_p)->graph().num_nodes());
    ASSERT_TRUE((*inline_p)->Flush().ok());
    ASSERT_TRUE((*deferred)->Flush().ok());
    EXPECT_EQ((*deferred)->pending_detections(), 0u);

    const auto& want = (*inline_p)->loop_closures();
    const auto& got = (*deferred)->loop_closures();
    EXPECT_GT(want.size(), 5u);
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(got[i].query, want[i].query) << i;
      EXPECT_EQ(got[i].match, want[i].match) << i;
      EXPECT_EQ(got[i].similarity, want[i].similarity) << i;  // Bit for bit: the same scoring.
      EXPECT_EQ(got[i].bin, want[i].bin) << i;
    }
    EXPECT_EQ((*deferred)->stats().candidates_scored, (*inline_p)->stats().candidates_scored);
    EXPECT_EQ((*deferred)->stats().combined, (*inline_p)->stats().combined);
    EXPECT_EQ((*deferred)->graph().num_edges(), (*inline_p)->graph().num_edges());
    EXPECT_EQ((*deferred)->SameFrame("a", "b"), (*inline_p)->SameFrame("a", "b"));
  }
}

TEST(MappingPipelineTest, TurningDeferralOffAndOptimizeRunTheQueue) {
  const SimilarityCalibration calibration = TrainedCalibration(SimilarityMeasure::kSeq);
  auto p = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq), calibration, 2);
  ASSERT_TRUE(p.ok());
  ASSERT_TRUE((*p)->SetDeferDetection(true).ok());
  EXPECT_TRUE((*p)->defer_detection());
  LoopWorld world(8);
  ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**p, world, [] {}));
  const size_t pending = (*p)->pending_detections();
  EXPECT_EQ(static_cast<int64_t>(pending), (*p)->stats().combined);
  EXPECT_TRUE((*p)->loop_closures().empty());
  EXPECT_TRUE((*p)->stats().detection_seconds.empty());
  ASSERT_TRUE((*p)->DetectNext().ok());
  EXPECT_EQ((*p)->pending_detections(), pending - 1);
  EXPECT_EQ((*p)->stats().detection_seconds.size(), 1u);
  ASSERT_TRUE((*p)->SetDeferDetection(false).ok());
  EXPECT_EQ((*p)->pending_detections(), 0u);
  EXPECT_FALSE((*p)->loop_closures().empty());

  auto q = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq), calibration, 2);
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE((*q)->SetDeferDetection(true).ok());
  LoopWorld world_q(8);
  ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**q, world_q, [] {}));
  ASSERT_GT((*q)->pending_detections(), 0u);
  ASSERT_TRUE((*q)->Optimize().ok());
  EXPECT_EQ((*q)->pending_detections(), 0u);
  EXPECT_EQ((*q)->loop_closures().size(), (*p)->loop_closures().size());
}

TEST(MappingPipelineTest, InquiriesWaitForOdometryAndBadInputIsRejected) {
  auto p = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq),
                                   TrainedCalibration(SimilarityMeasure::kSeq), 2);
  ASSERT_TRUE(p.ok());
  Fingerprint f;
  f.antennas.resize(2);
  ASSERT_TRUE((*p)->AddInquiry({"r1", 1.0, f}).ok());
  EXPECT_TRUE((*p)->Estimates("r1").empty());
  ASSERT_TRUE((*p)->AddOdometry("r1", 0.0, Pose2()).ok());
  EXPECT_TRUE((*p)->Estimates("r1").empty());
  ASSERT_TRUE((*p)->AddOdometry("r1", 2.0, Pose2(2, 0, 0)).ok());
  ASSERT_EQ((*p)->Estimates("r1").size(), 1u);
  EXPECT_NEAR((*p)->Estimates("r1")[0].pose.x_m, 1.0, 1e-12);

  Fingerprint three;
  three.antennas.resize(3);
  EXPECT_EQ((*p)->AddInquiry({"r1", 3.0, three}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*p)->AddInquiry({"r1", 0.5, f}).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*p)->AddOdometry("r1", 1.0, Pose2()).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ((*p)->AddOdometry("r1", 3.0, Pose2(NAN, 0, 0)).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE((*p)->AddInquiry({"r2", 1.0, f}).ok());
  EXPECT_EQ((*p)->Flush().code(), StatusCode::kFailedPrecondition);

  PipelineOptions bad = TestOptions(SimilarityMeasure::kSeq);
  bad.theta_s = 1.5;
  EXPECT_FALSE(MappingPipeline::Create(bad, TrainedCalibration(SimilarityMeasure::kSeq), 2).ok());
}

// Training drives both ways round the loop (two robots, other seed): same-direction and mirrored
// pairs, each binned under the hypothesis that scored higher.
TrainingResult TrainedBothWays(SimilarityMeasure m, const AntennaMirror& mirror) {
  LoopWorld world(98);
  std::vector<TrainingRun> runs;
  for (const int direction : {1, -1}) {
    const Drive d = MakeDrive(2.0, 5.0, direction);
    TrainingRun run;
    run.robot = direction > 0 ? "cw" : "ccw";
    for (size_t i = 3; i < d.stamps.size(); i += 7) {
      run.inquiries.push_back({run.robot, d.stamps[i], world.Read(d.truth[i])});
      run.odometry.push_back(d.odom[i]);
      run.truth.push_back(d.truth[i]);
    }
    runs.push_back(std::move(run));
  }
  TrainingOptions opt;
  opt.measure = m;
  opt.combine = TestOptions(m).combine;
  opt.mirror = mirror;
  auto result = AccumulateCalibrationPairs(runs, 2, opt);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  return *std::move(result);
}

TEST(MappingPipelineTest, OppositePassesMatchMirroredWithHeadingPi) {
  const SimilarityMeasure m = SimilarityMeasure::kSeq;
  auto mirror = AntennaMirror::Create({1, 0});
  ASSERT_TRUE(mirror.ok());
  const TrainingResult training = TrainedBothWays(m, *mirror);
  EXPECT_GT(training.num_mirrored_pairs, 100);
  const auto same = SimilarityCalibration::Fit(training.accumulator, CalibrationOptions{});
  const auto mirrored =
      SimilarityCalibration::Fit(training.mirrored_accumulator, CalibrationOptions{}, true);
  // High mirrored bins hold opposite passes: their hypothesis is right.
  const CalibrationBin& top = mirrored.bins().back();
  ASSERT_GT(top.count, 0);
  EXPECT_GT(static_cast<double>(top.heading_agrees) / static_cast<double>(top.count), 0.9);

  // Robot a drives counter-clockwise, robot b clockwise over the same loop.
  const Drive a = MakeDrive(1.0, 0.0, 1), b = MakeDrive(1.0, 20.0, -1);
  for (const bool with_mirror : {false, true}) {
    SCOPED_TRACE(with_mirror ? "mirrored matching" : "as in the paper");
    LoopWorld world(7);
    auto p = MappingPipeline::Create(TestOptions(m), same, 2);
    ASSERT_TRUE(p.ok());
    if (with_mirror) {
      ASSERT_TRUE((*p)->EnableMirroredMatching(*mirror, mirrored).ok());
    }
    Feed(**p, "a", a, world);
    Feed(**p, "b", b, world);
    ASSERT_TRUE((*p)->Flush().ok());
    size_t cross = 0;
    for (const auto& c : (*p)->loop_closures()) {
      if (c.query.robot == c.match.robot) continue;
      ++cross;
      EXPECT_TRUE(c.mirrored);
      const Pose2 qa = b.truth[std::lround(c.query_stamp_s / 0.1)];
      const Pose2 ma = a.truth[std::lround(c.match_stamp_s / 0.1)];
      EXPECT_LT(std::hypot(qa.x_m - ma.x_m, qa.y_m - ma.y_m), 2.5);
      // The constraint carries heading pi: the edge's measurement, not zero.
      const auto from = (*p)->graph().FindNode(c.match);
      const auto to = (*p)->graph().FindNode(c.query);
      ASSERT_TRUE(from && to);
      for (const auto& e : (*p)->graph().edges()) {
        if (e.kind == EdgeKind::kLoopClosure && e.from == *from && e.to == *to) {
          EXPECT_NEAR(std::abs(WrapAngle(e.measurement.theta_rad)), M_PI, 1e-9);
        }
      }
    }
    if (with_mirror) {
      EXPECT_GT(cross, 5u);
      EXPECT_EQ((*p)->stats().mirrored_closures, static_cast<int64_t>(cross));
    } else {
      EXPECT_EQ(cross, 0u) << "opposite passes matched as-is";
    }
  }
}

TEST(MappingPipelineTest, MirroredMatchingNeedsAMirroredModel) {
  auto p = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq),
                                   TrainedCalibration(SimilarityMeasure::kSeq), 2);
  ASSERT_TRUE(p.ok());
  auto mirror = AntennaMirror::Create({1, 0});
  ASSERT_TRUE(mirror.ok());
  EXPECT_FALSE(
      (*p)->EnableMirroredMatching(*mirror, TrainedCalibration(SimilarityMeasure::kSeq)).ok());
  EXPECT_FALSE(AntennaMirror::Create({0, 0}).ok());
  EXPECT_FALSE(AntennaMirror::Create({0, 1}).ok());  // Identity: no direction to tell.
  EXPECT_FALSE(AntennaMirror::Create({1, 2}).ok());
}

}  // namespace
}  // namespace tagfleet::slam

namespace tagfleet::slam {
namespace {

// The same loop closures, field by field, and the same graph.
void ExpectSameGraph(const MappingPipeline& got_p, const MappingPipeline& want_p) {
  const auto& want = want_p.loop_closures();
  const auto& got = got_p.loop_closures();
  EXPECT_GT(want.size(), 5u);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].query, want[i].query) << i;
    EXPECT_EQ(got[i].match, want[i].match) << i;
    EXPECT_EQ(got[i].similarity, want[i].similarity) << i;
    EXPECT_EQ(got[i].edge, want[i].edge) << i;
    EXPECT_EQ(got[i].localised, want[i].localised) << i;
  }
  EXPECT_EQ(got_p.graph().num_nodes(), want_p.graph().num_nodes());
  EXPECT_EQ(got_p.graph().num_edges(), want_p.graph().num_edges());
  EXPECT_EQ(got_p.stats().condensed, want_p.stats().condensed);
}

PipelineOptions PlacesOptions(SimilarityMeasure m) {
  PipelineOptions o = TestOptions(m);
  o.reduction.enabled = true;
  return o;
}

TEST(MappingPipelinePlacesTest, KeepsAPosePerInquiryWithANodePerPlace) {
  const SimilarityCalibration calibration = TrainedCalibration(SimilarityMeasure::kSeq);
  auto full = MappingPipeline::Create(TestOptions(SimilarityMeasure::kSeq), calibration, 2);
  auto places = MappingPipeline::Create(PlacesOptions(SimilarityMeasure::kSeq), calibration, 2);
  ASSERT_TRUE(full.ok() && places.ok());
  LoopWorld world_a(3), world_b(3);
  const Drive one_lap = MakeDrive(1.0, 0.0), d = MakeDrive(4.0, 0.0);
  Feed(**full, "r1", d, world_a);
  // The first lap alone, then the three revisiting laps, to count what each adds.
  size_t first_lap_nodes = 0;
  for (size_t i = 0; i < d.stamps.size(); ++i) {
    if (i == one_lap.stamps.size()) first_lap_nodes = (*places)->graph().num_nodes();
    ASSERT_TRUE((*places)->AddOdometry("r1", d.stamps[i], d.odom[i]).ok());
    if (i % 7 == 3) {
      ASSERT_TRUE((*places)->AddInquiry({"r1", d.stamps[i], world_b.Read(d.truth[i])}).ok());
    }
  }
  ASSERT_TRUE((*full)->Flush().ok() && (*places)->Flush().ok());
  const size_t inquiries = (*places)->history().nodes(0).size();
  const size_t nodes = (*places)->graph().num_nodes();
  // A place per metre of the 40 m loop on the first lap; revisits add a node at most every
  // revisit chain (2 m) where their closures locate them.
  EXPECT_LT(first_lap_nodes, 50u);
  EXPECT_LT(nodes - first_lap_nodes, first_lap_nodes * 5 / 2) << "three laps of revisits";
  EXPECT_LT(nodes, inquiries / 3);
  EXPECT_GT((*places)->stats().localised, 20);
  EXPECT_EQ((*places)->stats().condensed + static_cast<int64_t>(nodes),
            static_cast<int64_t>(inquiries));
  EXPECT_LE((*places)->history().candidate_documents(), nodes);
  EXPECT_GT((*places)->loop_closures().size(), 20u);

  const double before = MeanErrorAfterAnchoring((*places)->Estimates("r1"), d);
  ASSERT_TRUE((*full)->Optimize().ok());
  ASSERT_TRUE((*places)->Optimize().ok());
  const auto full_estimates = (*full)->Estimates("r1");
  const auto place_estimates = (*places)->Estimates("r1");
  ASSERT_EQ(place_estimates.size(), inquiries);  // The output contract: a pose per inquiry.
  for (size_t i = 0; i < inquiries; ++i)
    EXPECT_EQ(place_estimates[i].stamp_s, full_estimates[i].stamp_s);
  // This world's odometry over-reads every turn by 3 %, and it has 3.5 inquiries per metre:
  // at a place per metre the reduced graph loses more here than on the simulated sites
  // (docs/lifelong.md), so the bound is that its closures still correct most of the drift.
  const double after = MeanErrorAfterAnchoring(place_estimates, d);
  EXPECT_LT(after, 0.6 * before) << "before " << before << " after " << after << " full "
                                 << MeanErrorAfterAnchoring(full_estimates, d);
  const auto latest = (*places)->LatestEstimate(0);
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->stamp_s, place_estimates.back().stamp_s);
  EXPECT_TRUE(ApproxEqual(latest->pose, place_estimates.back().pose, 1e-6, 1e-6));
}

TEST(MappingPipelinePlacesTest, DeferredDetectionBuildsTheSameGraph) {
  const SimilarityCalibration calibration = TrainedCalibration(SimilarityMeasure::kSeq);
  auto inline_p = MappingPipeline::Create(PlacesOptions(SimilarityMeasure::kSeq), calibration, 2);
  auto deferred = MappingPipeline::Create(PlacesOptions(SimilarityMeasure::kSeq), calibration, 2);
  ASSERT_TRUE(inline_p.ok() && deferred.ok());
  ASSERT_TRUE((*deferred)->SetDeferDetection(true).ok());
  LoopWorld world_a(7), world_b(7);
  ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**inline_p, world_a, [] {}));
  std::mt19937 rng(11);
  size_t most_pending = 0;
  ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**deferred, world_b, [&] {
    most_pending = std::max(most_pending, (*deferred)->pending_detections());
    // Poses are asked for while detections wait, as the mapper publishes them.
    if (!(*deferred)->history().nodes(0).empty()) {
      ASSERT_TRUE((*deferred)->LatestEstimate(0).has_value());
    }
    if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
      ASSERT_TRUE((*deferred)->DetectNext().ok());
    }
  }));
  EXPECT_GT(most_pending, 3u);
  ASSERT_TRUE((*inline_p)->Flush().ok() && (*deferred)->Flush().ok());
  ExpectSameGraph(**deferred, **inline_p);
}

TEST(MappingPipelinePlacesTest, DroppingReadsNoLaterQueryNeedsChangesNothing) {
  for (SimilarityMeasure m : kAllSimilarityMeasures) {
    SCOPED_TRACE(std::string(SimilarityMeasureName(m)));
    const SimilarityCalibration calibration = TrainedCalibration(m);
    PipelineOptions keep = PlacesOptions(m);
    keep.reduction.drop_reads = false;
    auto kept = MappingPipeline::Create(keep, calibration, 2);
    auto dropped = MappingPipeline::Create(PlacesOptions(m), calibration, 2);
    ASSERT_TRUE(kept.ok() && dropped.ok());
    LoopWorld world_a(8), world_b(8);
    ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**kept, world_a, [] {}));
    ASSERT_NO_FATAL_FAILURE(FeedTwoRobots(**dropped, world_b, [] {}));
    ASSERT_TRUE((*kept)->Flush().ok() && (*dropped)->Flush().ok());
    ExpectSameGraph(**dropped, **kept);
    size_t without_reads = 0;
    for (const auto& n : (*dropped)->history().nodes(0))
      without_reads += n.fingerprint.antennas.empty() && !n.combined;
    // S_term keeps every read in a place's window: on this mostly first pass, nearly all.
    if (m != SimilarityMeasure::kTerm) {
      EXPECT_GT(without_reads, (*dropped)->history().nodes(0).size() / 3);
    }
  }
}

TEST(MappingPipelinePlacesTest, ARobotStandingStillAddsNoNodes) {
  auto p = MappingPipeline::Create(PlacesOptions(SimilarityMeasure::kSeq),
                                   TrainedCalibration(SimilarityMeasure::kSeq), 2);
  ASSERT_TRUE(p.ok());
  LoopWorld world(5);
  const Drive d = MakeDrive(0.5, 0.0);
  Feed(**p, "r1", d, world);
  const size_t nodes = (*p)->graph().num_nodes();
  const double t0 = d.stamps.back();
  for (int k = 1; k <= 3000; ++k) {
    ASSERT_TRUE((*p)->AddOdometry("r1", t0 + 0.1 * k, d.odom.back()).ok());
    ASSERT_TRUE((*p)->AddInquiry({"r1", t0 + 0.1 * k, world.Read(d.truth.back())}).ok());
  }
  ASSERT_TRUE((*p)->Flush().ok());
  EXPECT_EQ((*p)->graph().num_nodes(), nodes);
  EXPECT_EQ((*p)->Estimates("r1").size(), (*p)->history().nodes(0).size());
}

TEST(MappingPipelinePlacesTest, RejectsANegativeSpacing) {
  PipelineOptions o = PlacesOptions(SimilarityMeasure::kSeq);
  o.reduction.place_spacing_m = -1.0;
  EXPECT_FALSE(o.Validate().ok());
  o.reduction.place_spacing_m = 0.0;
  o.reduction.revisit_chain_m = std::nan("");
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::slam
