#include "slam/eval/rigid_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace tagfleet::slam {
namespace {

std::vector<Eigen::Vector2d> RandomPoints(std::mt19937& rng, size_t n) {
  std::uniform_real_distribution<double> coord(-30.0, 30.0);
  std::vector<Eigen::Vector2d> points;
  for (size_t i = 0; i < n; ++i) points.emplace_back(coord(rng), coord(rng));
  return points;
}

std::vector<Eigen::Vector2d> Transformed(const Pose2& t, const std::vector<Eigen::Vector2d>& p) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : p) out.push_back(t.TransformPoint(q));
  return out;
}

// Points with their centroid at the origin, so that closed forms below stay short.
std::vector<Eigen::Vector2d> Centred(std::vector<Eigen::Vector2d> p) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : p) mean += q;
  mean /= static_cast<double>(p.size());
  for (auto& q : p) q -= mean;
  return p;
}

TEST(AlignRigid2dTest, RecoversRandomRigidMotionsExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-100.0, 100.0);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_int_distribution<size_t> count(2, 60);
  for (int trial = 0; trial < 500; ++trial) {
    const auto source = RandomPoints(rng, count(rng));
    const Pose2 motion(offset(rng), offset(rng), angle(rng));
    const Pose2 found = AlignRigid2d(source, Transformed(motion, source));
    EXPECT_TRUE(ApproxEqual(found, motion, 1e-9, 1e-12))
        << "trial " << trial << ": found " << found.x_m << " " << found.y_m << " "
        << found.theta_rad << ", expected " << motion.x_m << " " << motion.y_m << " "
        << motion.theta_rad;
  }
}

TEST(AlignRigid2dTest, IdenticalListsGiveIdentity) {
  std::mt19937 rng(11);
  const auto points = RandomPoints(rng, 20);
  EXPECT_TRUE(ApproxEqual(AlignRigid2d(points, points), Pose2::Identity(), 1e-12, 1e-15));
}

TEST(AlignRigid2dTest, SinglePointIsPureTranslation) {
  const std::vector<Eigen::Vector2d> source = {{1.0, 2.0}};
  const std::vector<Eigen::Vector2d> target = {{-3.0, 5.5}};
  const Pose2 found = AlignRigid2d(source, target);
  EXPECT_EQ(found.theta_rad, 0.0);
  EXPECT_DOUBLE_EQ(found.x_m, -4.0);
  EXPECT_DOUBLE_EQ(found.y_m, 3.5);
}

// Moving point k of a centred set by d gives (using sum a_i = 0)
//   theta = atan2(a_k x d, sum |a_i|^2 + a_k . d),  t = mean(target) - R(theta) mean(source) = d/n.
TEST(AlignRigid2dTest, OnePointOffsetMatchesClosedForm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> shift(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    const auto source = Centred(RandomPoints(rng, 12));
    auto target = source;
    const size_t k = static_cast<size_t>(trial) % source.size();
    const Eigen::Vector2d d(shift(rng), shift(rng));
    target[k] += d;
    double sum_sq = 0.0;
    for (const auto& a : source) sum_sq += a.squaredNorm();
    const Eigen::Vector2d& a = source[k];
    const double expected_theta = std::atan2(a.x() * d.y() - a.y() * d.x(), sum_sq + a.dot(d));
    const Eigen::Vector2d expected_t = d / static_cast<double>(source.size());
    const Pose2 found = AlignRigid2d(source, target);
    EXPECT_NEAR(found.theta_rad, expected_theta, 1e-12) << "trial " << trial;
    EXPECT_NEAR(found.x_m, expected_t.x(), 1e-12) << "trial " << trial;
    EXPECT_NEAR(found.y_m, expected_t.y(), 1e-12) << "trial " << trial;
  }
}

// A radial offset of one point of a regular polygon leaves the rotation at 0 and shifts by d/n.
TEST(AlignRigid2dTest, RadialOffsetOfPolygonCornerOnlyTranslates) {
  constexpr int kCorners = 8;
  std::vector<Eigen::Vector2d> source;
  for (int i = 0; i < kCorners; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / kCorners;
    source.emplace_back(4.0 * std::cos(phi), 4.0 * std::sin(phi));
  }
  auto target = source;
  const Eigen::Vector2d d = 0.8 * source[3].normalized();
  target[3] += d;
  const Pose2 found = AlignRigid2d(source, target);
  EXPECT_NEAR(found.theta_rad, 0.0, 1e-15);
  EXPECT_NEAR(found.x_m, d.x() / kCorners, 1e-15);
  EXPECT_NEAR(found.y_m, d.y() / kCorners, 1e-15);
}

// Noise that sums to zero and has no net moment about the centroid (opposite points pushed
// apart equally) does not move the alignment: the result is the rigid motion itself.
TEST(AlignRigid2dTest, SymmetricNoiseLeavesMotionUnchanged) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Eigen::Vector2d> source, noisy;
    for (int pair = 0; pair < 10; ++pair) {
      const Eigen::Vector2d p(coord(rng), coord(rng));
      const Eigen::Vector2d n = 0.3 * p.normalized();
      source.push_back(p);
      source.push_back(-p);
      noisy.push_back(p + n);
      noisy.push_back(-p - n);
    }
    const Pose2 motion(coord(rng), coord(rng), angle(rng));
    const Pose2 found = AlignRigid2d(source, Transformed(motion, noisy));
    EXPECT_TRUE(ApproxEqual(found, motion, 1e-9, 1e-12)) << "trial " << trial;
  }
}

TEST(AlignRigid2dTest, CoincidentPointsGiveZeroRotation) {
  const std::vector<Eigen::Vector2d> source(5, Eigen::Vector2d(1.0, 1.0));
  const std::vector<Eigen::Vector2d> target(5, Eigen::Vector2d(2.0, 0.0));
  const Pose2 found = AlignRigid2d(source, target);
  EXPECT_EQ(found.theta_rad, 0.0);
  EXPECT_DOUBLE_EQ(found.x_m, 1.0);
  EXPECT_DOUBLE_EQ(found.y_m, -1.0);
}

TEST(AlignRigid2dDeathTest, MismatchedSizesAbort) {
  const std::vector<Eigen::Vector2d> one = {{0.0, 0.0}};
  const std::vector<Eigen::Vector2d> two = {{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_DEATH(AlignRigid2d(one, two), "");
}

}  // namespace
}  // namespace tagfleet::slam
