#include "slam/tagmap/tag_map.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <utility>

#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_posterior.h"
#include "slam/tagmap/tagmap_test_util.h"

namespace tagfleet::slam {
namespace {

// Ground-truth sensor of the test world: antenna 0 looks left, antenna 1 right; per-round
// detection falls off with distance and is zero behind the boresight side.
double TrueRate(int antenna, const Eigen::Vector2d& local) {
  const double side = antenna == 0 ? local.y() : -local.y();
  if (side <= 0.0) return 0.0;
  const double d = local.norm();
  return 0.9 * std::exp(-d * d / (2.0 * 1.5 * 1.5));
}

Fingerprint Read(const Pose2& pose, const std::vector<Eigen::Vector2d>& tags, std::mt19937& rng) {
  Fingerprint f;
  f.antennas.resize(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Pose2 inv = pose.Inverse();
  for (size_t k = 0; k < tags.size(); ++k) {
    const Eigen::Vector2d local = inv.TransformPoint(tags[k]);
    for (int a = 0; a < 2; ++a) {
      uint32_t count = 0;
      for (int r = 0; r < 8; ++r) count += u(rng) < TrueRate(a, local);
      if (count) f.antennas[a].push_back({static_cast<TagIndex>(k), count});
    }
  }
  return f;
}

// Tags on both sides of a 30 m aisle at 1.2 m from its centre line.
std::vector<Eigen::Vector2d> AisleTags(std::mt19937& rng) {
  std::vector<Eigen::Vector2d> tags;
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (double x = 1.0; x < 29.0; x += 1.0) {
    tags.push_back({x + jitter(rng), 1.2 + jitter(rng)});
    tags.push_back({x + jitter(rng), -1.2 + jitter(rng)});
  }
  return tags;
}

// Back and forth along the aisle, inquiries every 0.3 m.
std::vector<Pose2> Passes(int passes) {
  std::vector<Pose2> poses;
  for (int p = 0; p < passes; ++p) {
    const bool forward = p % 2 == 0;
    for (double s = 0.0; s <= 30.0; s += 0.3)
      poses.push_back(forward ? Pose2(s, 0.1 * p - 0.2, 0.0)
                              : Pose2(30.0 - s, 0.1 * p - 0.2, M_PI));
  }
  return poses;
}

DetectionModel TrainModel() {
  std::mt19937 rng(1);
  const auto tags = AisleTags(rng);
  DetectionModelTrainer trainer(2, DetectionModelOptions{});
  for (const Pose2& pose : Passes(6)) trainer.Add(pose, Read(pose, tags, rng), tags);
  return trainer.Fit();
}

// A one-antenna model on the 0.25 m, ±8 m grid with rate(x, y) in the robot frame.
template <typename Rate>
DetectionModel OneAntennaModel(Rate rate_at) {
  const double cell = 0.25, half = 8.0;
  const int side = static_cast<int>(2 * half / cell);
  std::vector<std::vector<float>> rate(1, std::vector<float>(side * side));
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c)
      rate[0][r * side + c] =
          static_cast<float>(rate_at((c + 0.5) * cell - half, (r + 0.5) * cell - half));
  return DetectionModel(1, cell, half, 8, rate, 1e-4);
}

// Sees both sides alike, 1.5 m from the path.
double BothSidesRate(double x, double y) {
  const double d = std::hypot(x, std::abs(y) - 1.5);
  return 0.9 * std::exp(-d * d / 0.5) + 1e-3;
}

TEST(DetectionModelTest, LearnsTheSideAndTheFalloff) {
  const DetectionModel model = TrainModel();
  EXPECT_EQ(model.max_count(), 8);
  // Left antenna: high rate close on the left, low on the right and far away.
  EXPECT_GT(model.Rate(0, {0.0, 1.2}), 0.5);
  EXPECT_LT(model.Rate(0, {0.0, -1.2}), 0.05);
  EXPECT_LT(model.Rate(0, {5.0, 1.2}), 0.05);
  EXPECT_NEAR(model.Rate(1, {0.0, -1.2}), TrueRate(1, {0.0, -1.2}), 0.15);
  EXPECT_LT(model.LogLikelihood(0, {0.0, -1.2}, 5), model.LogLikelihood(0, {0.0, 1.2}, 5));
  EXPECT_GT(model.ReachM(), 2.0);
  EXPECT_LT(model.ReachM(), 8.0);
}

TEST(TagMapTest, LocalisesTagsFromDetectionsAndNonDetections) {
  const DetectionModel model = TrainModel();
  std::mt19937 rng(2);
  const auto tags = AisleTags(rng);
  TagMap map(model, TagMapOptions{});
  uint32_t i = 0;
  for (const Pose2& pose : Passes(2))
    map.AddInquiry({0, i++}, i * 0.5, Read(pose, tags, rng), pose);
  const auto recomputed = map.Recompute();
  EXPECT_EQ(recomputed.size(), tags.size());
  double sum = 0.0;
  int inside = 0;
  for (const auto& [tag, e] : map.entries()) {
    ASSERT_TRUE(e.estimate.valid);
    const Eigen::Vector2d err = e.estimate.mean - tags[tag];
    sum += err.norm();
    // Inside the 95 % ellipse: Mahalanobis² below the chi-square(2) quantile 5.991.
    inside += err.dot(e.estimate.covariance.inverse() * err) <= 5.991;
    EXPECT_GT(e.num_reads, 0);
  }
  const double mean_error = sum / map.entries().size();
  EXPECT_LT(mean_error, 0.5);
  EXPECT_GE(inside, static_cast<int>(0.8 * map.entries().size()));
}

TEST(TagMapTest, RecomputesOnlyWhatMovedAndFollowsTheTrajectory) {
  const DetectionModel model = TrainModel();
  std::mt19937 rng(3);
  const auto tags = AisleTags(rng);
  TagMap map(model, TagMapOptions{});
  const auto poses = Passes(1);
  for (uint32_t i = 0; i < poses.size(); ++i)
    map.AddInquiry({0, i}, i, Read(poses[i], tags, rng), poses[i]);
  map.Recompute();
  EXPECT_TRUE(map.Recompute().empty());  // Nothing changed.
  // Shift the last 10 inquiries (the aisle's end) by 1 m: only tags near them are redone.
  const auto before = map.entries();
  for (uint32_t i = poses.size() - 10; i < poses.size(); ++i) {
    Pose2 p = poses[i];
    p.y_m += 1.0;
    map.UpdatePose({0, i}, p);
  }
  const auto redone = map.Recompute();
  EXPECT_FALSE(redone.empty());
  EXPECT_LT(redone.size(), tags.size() / 2);
  // Redone tags lie within the sensor reach of the moved inquiries (x >= 27.3 m).
  for (TagIndex t : redone) EXPECT_GT(tags[t].x(), 27.3 - 2.0 * model.ReachM());
  // A tag far from the moved part keeps its estimate.
  EXPECT_EQ(map.entries().at(0).estimate.mean, before.at(0).estimate.mean);
}

TEST(TagMapTest, ACancelledRecomputeLeavesTheRestForTheNextCall) {
  const DetectionModel model = TrainModel();
  std::mt19937 rng(3);
  const auto tags = AisleTags(rng);
  const auto poses = Passes(1);
  TagMap whole(model, TagMapOptions{}), cut(model, TagMapOptions{});
  for (uint32_t i = 0; i < poses.size(); ++i) {
    const Fingerprint f = Read(poses[i], tags, rng);
    whole.AddInquiry({0, i}, i, f, poses[i]);
    cut.AddInquiry({0, i}, i, f, poses[i]);
  }
  const auto all = whole.Recompute();
  ASSERT_GT(all.size(), 5u);
  int asked = 0;
  const auto first = cut.Recompute([&] { return ++asked > 5; });
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(cut.num_pending(), all.size() - 5);
  const auto rest = cut.Recompute();
  EXPECT_EQ(cut.num_pending(), 0u);
  std::vector<TagIndex> both(first);
  both.insert(both.end(), rest.begin(), rest.end());
  EXPECT_EQ(both, all);
  for (TagIndex t : all) {
    EXPECT_EQ(cut.entries().at(t).estimate.mean, whole.entries().at(t).estimate.mean);
    EXPECT_EQ(cut.entries().at(t).num_reads, whole.entries().at(t).num_reads);
  }
  EXPECT_TRUE(cut.Recompute().empty());
}

TEST(DetectionModelTest, LearnsHowFarTagsLieFromThePath) {
  // The aisle's tags sit 1.2 +- 0.2 m beside passes 0-0.5 m off the centre line, every 0.3 m.
  const DetectionModel model = TrainModel();
  EXPECT_GT(model.path_prior_m(), 0.9);
  EXPECT_LT(model.path_prior_m(), 1.7);
}

TEST(TagPosteriorTest, PathPriorCutsTheRangeRidgeOfAOneSidedTag) {
  // An antenna that tells the side and the bearing but not the range (the same rate from 0.5 to
  // 6 m to the left): a tag seen from one straight pass lies anywhere on a ridge away from the
  // path, unless the prior says tags are near the path.
  const DetectionModel model = OneAntennaModel(
      [](double x, double y) { return std::abs(x) < 0.5 && y > 0.5 && y < 6.0 ? 0.6 : 1e-3; });
  const Eigen::Vector2d tag(5.0, 1.2);
  const std::vector<TagObservation> obs = testing::StraightPass(model, tag);
  TagPosteriorOptions none;
  none.path_prior_m = 0.0;
  TagPosteriorOptions prior;
  prior.path_prior_m = 1.5;
  prior.path_prior_floor = 0.0;
  const TagEstimate a = EstimateTagPosition(obs, model, none);
  const TagEstimate b = EstimateTagPosition(obs, model, prior);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_GT(a.mean.y(), 2.5);  // The middle of the 0.5-6 m ridge.
  EXPECT_LT(std::abs(b.mean.y() - tag.y()), 0.6);
  EXPECT_LT(b.covariance(1, 1), 0.5 * a.covariance(1, 1));
  EXPECT_NEAR(b.mean.x(), tag.x(), 0.3);
  // With a floor the far part of the ridge keeps some prior: the estimate lies between, and the
  // covariance still reaches out there.
  TagPosteriorOptions floored = prior;
  floored.path_prior_floor = 0.2;
  const TagEstimate f = EstimateTagPosition(obs, model, floored);
  EXPECT_GT(f.mean.y(), b.mean.y() + 0.1);
  EXPECT_LT(f.mean.y(), a.mean.y() - 0.1);
  EXPECT_GT(f.covariance(1, 1), 1.5 * b.covariance(1, 1));
  // A model without a learned distance adds no prior by default.
  const TagEstimate c = EstimateTagPosition(obs, model, TagPosteriorOptions{});
  EXPECT_EQ(c.mean, a.mean);
}

TEST(TagPosteriorTest, PathPriorFloorIsExactWhereTheFallOffMeetsIt) {
  // The fall-off is capped where it meets the floor (cells beyond are not visited): a floor just
  // above e^-8 (the cap at 4 sigma without a floor) must give the no-floor posterior.
  const DetectionModel model = OneAntennaModel(
      [](double x, double y) { return std::abs(x) < 0.5 && y > 0.5 && y < 6.0 ? 0.6 : 1e-3; });
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.2});
  TagPosteriorOptions a;
  a.path_prior_m = 1.5;
  a.path_prior_floor = 0.0;
  TagPosteriorOptions b = a;
  b.path_prior_floor = 1.001 * std::exp(-8.0);
  const TagEstimate ea = EstimateTagPosition(obs, model, a);
  const TagEstimate eb = EstimateTagPosition(obs, model, b);
  EXPECT_NEAR((ea.mean - eb.mean).norm(), 0.0, 1e-4);
  EXPECT_NEAR(ea.covariance(1, 1), eb.covariance(1, 1), 1e-4);
}

TEST(TagPosteriorTest, AmbiguousSideGivesTwoModes) {
  // One antenna that sees both sides alike, one straight pass: left and right of the path explain
  // the reads equally well, and the estimate must say so.
  const DetectionModel model = OneAntennaModel(BothSidesRate);
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  const TagEstimate e = EstimateTagPosition(obs, model, TagPosteriorOptions{});
  ASSERT_TRUE(e.valid);
  EXPECT_EQ(e.num_modes, 2);
  EXPECT_NEAR(e.mean.x(), 5.0, 0.3);
  EXPECT_NEAR(e.mean.y(), 0.0, 0.3);               // Between the modes...
  EXPECT_GT(e.covariance(1, 1), 1.5 * 1.5 * 0.8);  // ...and the covariance spans both.
  EXPECT_LT(e.peak_mass, 0.6);
}

TEST(TagPosteriorTest, MainModeSummaryKeepsToOneSide) {
  // The ambiguous case again: summarised over the main mode, the estimate sits on one side.
  const DetectionModel model = OneAntennaModel(BothSidesRate);
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  TagPosteriorOptions options;
  options.summary = TagSummary::kMainMode;
  const TagEstimate e = EstimateTagPosition(obs, model, options);
  EXPECT_EQ(e.num_modes, 2);
  EXPECT_NEAR(std::abs(e.mean.y()), 1.5, 0.3);
  EXPECT_LT(e.covariance(1, 1), 0.5);
  EXPECT_LT(e.summary_mass, 0.6);
}

// The same posterior summarised by its whole-grid mean and by its spatial median.
std::pair<TagEstimate, TagEstimate> GridMeanAndMedian(std::span<const TagObservation> obs,
                                                      const DetectionModel& model) {
  TagPosteriorOptions grid;
  grid.summary = TagSummary::kWholeGrid;
  TagPosteriorOptions median;
  median.summary = TagSummary::kMedian;
  return {EstimateTagPosition(obs, model, grid), EstimateTagPosition(obs, model, median)};
}

TEST(TagPosteriorTest, SpatialMedianSitsInTheHeavierModeWhereTheMeanFallsBetween) {
  // Both sides explain the reads, the left one a little better (weak evidence, weight 0.3 per
  // inquiry, keeps both modes alive): the mean lands in the aisle between the modes, far from
  // either; the spatial median (the least expected distance) stays with the heavier one, and the
  // covariance about it still spans both.
  const DetectionModel model = OneAntennaModel([](double x, double y) {
    const double d = std::hypot(x, std::abs(y) - 1.5);
    return (y > 0.0 ? 0.9 : 0.8) * std::exp(-d * d / 0.5) + 1e-3;
  });
  std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  for (TagObservation& o : obs) o.weight = 0.3;
  const auto [a, b] = GridMeanAndMedian(obs, model);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_EQ(b.num_modes, 2);
  EXPECT_GT(b.peak_mass, 0.5);
  EXPECT_LT(a.mean.y(), 0.5);
  EXPECT_NEAR(b.mean.y(), 1.5, 0.4);
  EXPECT_NEAR(b.mean.x(), 5.0, 0.3);
  EXPECT_GT(b.covariance(1, 1), 1.0);
}

TEST(TagPosteriorTest, SpatialMedianOfASymmetricPosteriorIsItsMean) {
  const DetectionModel model = OneAntennaModel(BothSidesRate);
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  const auto [a, b] = GridMeanAndMedian(obs, model);
  EXPECT_NEAR((a.mean - b.mean).norm(), 0.0, 0.05);
  EXPECT_NEAR(a.covariance(1, 1), b.covariance(1, 1), 0.05);
}

TEST(TagPosteriorTest, SitePlanPicksTheSideWithAShelf) {
  // The reads cannot tell left from right; a plan with a shelf on the left only can.
  const DetectionModel model = OneAntennaModel(BothSidesRate);
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  TagPosteriorOptions options;
  const TagEstimate without = EstimateTagPosition(obs, model, options);
  options.site_plan = std::make_shared<const SitePlan>(std::vector<PlanArea>{{0, 1.5, 10, 2.5}});
  const TagEstimate e = EstimateTagPosition(obs, model, options);
  ASSERT_TRUE(e.valid && without.valid);
  EXPECT_EQ(e.num_modes, 1);
  EXPECT_NEAR(e.mean.x(), 5.0, 0.3);
  EXPECT_NEAR(e.mean.y(), 1.5, 0.3);
  // The floor keeps a tenth of the prior on the right, so some spread remains...
  EXPECT_LT(e.covariance(1, 1), 0.5 * without.covariance(1, 1));
  // ...and without a floor (a fall-off of e^-8 at most) hardly any.
  options.site_plan_floor = 0.0;
  const TagEstimate hard = EstimateTagPosition(obs, model, options);
  EXPECT_NEAR(hard.mean.y(), 1.5, 0.3);
  EXPECT_LT(hard.covariance(1, 1), 0.5);

  // Shelves on both sides leave the ambiguity as it was.
  options.site_plan = std::make_shared<const SitePlan>(
      std::vector<PlanArea>{{0, 1.5, 10, 2.5}, {0, -2.5, 10, -1.5}});
  const TagEstimate both = EstimateTagPosition(obs, model, options);
  EXPECT_EQ(both.num_modes, 2);
  EXPECT_NEAR(both.mean.y(), 0.0, 0.3);
}

TEST(TagPosteriorTest, PathPriorFloorDefaultsDependOnTheSitePlan) {
  TagPosteriorOptions o;
  EXPECT_DOUBLE_EQ(PathPriorFloor(o), 0.2);
  o.site_plan = std::make_shared<const SitePlan>();  // An empty plan is no plan.
  EXPECT_DOUBLE_EQ(PathPriorFloor(o), 0.2);
  o.site_plan = std::make_shared<const SitePlan>(std::vector<PlanArea>{{0, 0, 1, 1}});
  EXPECT_DOUBLE_EQ(PathPriorFloor(o), 0.5);
  o.path_prior_floor = 0.0;
  EXPECT_DOUBLE_EQ(PathPriorFloor(o), 0.0);
}

TEST(TagPosteriorTest, SitePlanCoveringEverythingChangesNothing) {
  const DetectionModel model = OneAntennaModel(BothSidesRate);
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, 1.5});
  TagPosteriorOptions options;
  options.path_prior_floor = 0.2;
  const TagEstimate without = EstimateTagPosition(obs, model, options);
  options.site_plan =
      std::make_shared<const SitePlan>(std::vector<PlanArea>{{-100, -100, 100, 100}});
  const TagEstimate with = EstimateTagPosition(obs, model, options);
  EXPECT_EQ(with.mean, without.mean);
  EXPECT_EQ(with.covariance, without.covariance);
}

TEST(TagPosteriorTest, SitePlanFloorKeepsATagOffThePlanPossible) {
  // One-sided reads put the tag on the right, where the plan has no shelf (one the plan
  // misses): the floor bounds the prior, so the reads still win.
  const DetectionModel model = OneAntennaModel([](double x, double y) {
    const double d = std::hypot(x, y + 1.5);
    return 0.9 * std::exp(-d * d / 0.5) + 1e-3;
  });
  const std::vector<TagObservation> obs = testing::StraightPass(model, {5.0, -1.5});
  TagPosteriorOptions options;
  options.site_plan = std::make_shared<const SitePlan>(std::vector<PlanArea>{{0, 1.5, 10, 2.5}});
  options.site_plan_floor = 0.05;
  const TagEstimate e = EstimateTagPosition(obs, model, options);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.mean.y(), -1.5, 0.3);
}

TEST(TagPosteriorTest, WeightsAndTemperatureWidenThePosterior) {
  const DetectionModel model = TrainModel();
  std::mt19937 rng(5);
  const std::vector<Eigen::Vector2d> tags = {{5.0, 1.2}};
  std::vector<TagObservation> obs;
  for (double s = 0.0; s <= 10.0; s += 0.3) {
    const Pose2 pose(s, 0.0, 0.0);
    const Fingerprint f = Read(pose, tags, rng);
    TagObservation o;
    o.pose = pose;
    o.counts = {f.antennas[0].empty() ? 0u : f.antennas[0][0].count,
                f.antennas[1].empty() ? 0u : f.antennas[1][0].count};
    obs.push_back(o);
  }
  const TagEstimate plain = EstimateTagPosition(obs, model, TagPosteriorOptions{});
  for (auto& o : obs) o.weight = 0.25;
  const TagEstimate weighted = EstimateTagPosition(obs, model, TagPosteriorOptions{});
  for (auto& o : obs) o.weight = 1.0;
  TagPosteriorOptions tempered;
  tempered.temperature = 4.0;
  const TagEstimate hot = EstimateTagPosition(obs, model, tempered);
  // A weight of 1/4 on every observation is the same as a temperature of 4.
  EXPECT_NEAR(weighted.covariance.determinant(), hot.covariance.determinant(), 1e-9);
  EXPECT_GT(weighted.covariance.determinant(), 2.0 * plain.covariance.determinant());
  EXPECT_LT((plain.mean - tags[0]).norm(), 0.5);
}

TEST(TagMapTest, InquiriesAtOnePlaceShareOneObservationsWeight) {
  // A robot standing still inquires many times at one place: with the per-place weights the
  // estimate is as confident as from one inquiry there, without them far more.
  const DetectionModel model = TrainModel();
  std::mt19937 rng(7);
  const std::vector<Eigen::Vector2d> tags = {{0.5, 1.0}};
  auto run = [&](double correlation_m) {
    TagMapOptions options;
    options.correlation_m = correlation_m;
    TagMap map(model, options);
    for (uint32_t i = 0; i < 40; ++i) {
      const Pose2 pose(0.0, 0.0, 0.0);
      map.AddInquiry({0, i}, i, Read(pose, tags, rng), pose);
    }
    map.Recompute();
    return map.entries().at(0).estimate;
  };
  const TagEstimate weighted = run(0.5), unweighted = run(0.0);
  EXPECT_GT(weighted.covariance.determinant(), 5.0 * unweighted.covariance.determinant());
}

TEST(DetectionModelTest, GainClassesSeparateWeakFromStrongTags) {
  // Half the tags read at a third of the rate of the others everywhere.
  std::mt19937 rng(3);
  const auto tags = AisleTags(rng);
  DetectionModelOptions options;
  options.gain_classes = 2;
  DetectionModelTrainer trainer(2, options);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Pose2& pose : Passes(6)) {
    Fingerprint f;
    f.antennas.resize(2);
    const Pose2 inv = pose.Inverse();
    for (size_t k = 0; k < tags.size(); ++k) {
      const double gain = k % 2 == 0 ? 1.0 : 1.0 / 3.0;
      for (int a = 0; a < 2; ++a) {
        uint32_t count = 0;
        for (int r = 0; r < 8; ++r)
          count += u(rng) < gain * TrueRate(a, inv.TransformPoint(tags[k]));
        if (count) f.antennas[a].push_back({static_cast<TagIndex>(k), count});
      }
    }
    trainer.Add(pose, f, tags);
  }
  const DetectionModel model = trainer.Fit();
  ASSERT_EQ(model.num_gain_classes(), 2);
  EXPECT_NEAR(model.gain_class_weight(0), 0.5, 1e-9);
  const double weak = model.gain_class(0).Rate(0, {0.0, 1.2});
  const double strong = model.gain_class(1).Rate(0, {0.0, 1.2});
  EXPECT_NEAR(strong, TrueRate(0, {0.0, 1.2}), 0.15);
  EXPECT_NEAR(weak, TrueRate(0, {0.0, 1.2}) / 3.0, 0.1);
}

TEST(DetectionModelTest, OverdispersedCountsGiveAFiniteConcentration) {
  // Counts whose rate varies per inquiry (Beta(1, 1)) are far from Binomial: the fitted
  // concentration is small; Binomial counts give none or a large one.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto fit = [&](bool overdispersed) {
    DetectionModelOptions options;
    options.gain_classes = 1;
    DetectionModelTrainer trainer(1, options);
    const std::vector<Eigen::Vector2d> tag = {{0.0, 1.0}};
    for (int i = 0; i < 4000; ++i) {
      const double q = overdispersed ? u(rng) : 0.5;
      Fingerprint f;
      f.antennas.resize(1);
      uint32_t count = 0;
      for (int r = 0; r < 8; ++r) count += u(rng) < q;
      if (count) f.antennas[0].push_back({0, count});
      trainer.Add(Pose2(0.0, 0.0, 0.0), f, tag);
    }
    return trainer.Fit().concentration();
  };
  const double over = fit(true);
  EXPECT_GT(over, 0.5);
  EXPECT_LT(over, 4.0);
  const double plain = fit(false);
  EXPECT_TRUE(plain == 0.0 || plain > 50.0) << plain;
}

TEST(TagPosteriorTest, NoDetectionNoEstimate) {
  const DetectionModel model = TrainModel();
  std::vector<TagObservation> obs(3);
  for (auto& o : obs) o.counts = {0, 0};
  EXPECT_FALSE(EstimateTagPosition(obs, model, TagPosteriorOptions{}).valid);
}

}  // namespace
}  // namespace tagfleet::slam
