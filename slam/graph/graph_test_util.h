#ifndef TAGFLEET_SLAM_GRAPH_GRAPH_TEST_UTIL_H_
#define TAGFLEET_SLAM_GRAPH_GRAPH_TEST_UTIL_H_

// Seeded synthetic pose graphs for the graph library's tests (header-only, test code only).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "slam/core/pose2.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam::testing {

// A walk on a 1 m grid inside [0, size_m]²: one cell per step, turning left or right at random,
// so it revisits places and loop closures exist. Headings accumulate over many turns.
inline std::vector<Pose2> GridWalk(std::mt19937& rng, size_t num_poses, const Pose2& start,
                                   int size_cells = 8) {
  std::vector<Pose2> poses{start};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int cx = 0, cy = 0, dir = 0;  // dir in quarter turns, relative to start's heading.
  double heading = start.theta_rad;
  while (poses.size() < num_poses) {
    int turn = 0;
    const double r = u(rng);
    if (r < 0.2)
      turn = 1;
    else if (r < 0.4)
      turn = -1;
    for (int attempt = 0; attempt < 4; ++attempt) {
      const int d = ((dir + turn) % 4 + 4) % 4;
      const int nx = cx + (d == 0) - (d == 2), ny = cy + (d == 1) - (d == 3);
      if (nx >= 0 && ny >= 0 && nx <= size_cells && ny <= size_cells) break;
      ++turn;
    }
    dir += turn;
    heading += turn * M_PI / 2;
    const int d = ((dir % 4) + 4) % 4;
    cx += (d == 0) - (d == 2);
    cy += (d == 1) - (d == 3);
    poses.push_back(start * Pose2(cx, cy, WrapAngle(heading - start.theta_rad)));
  }
  return poses;
}

inline Eigen::Matrix3d DiagonalInformation(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1 / (sigma_m * sigma_m), 1 / (sigma_m * sigma_m),
                         1 / (sigma_rad * sigma_rad))
      .asDiagonal();
}

inline Pose2 Perturb(std::mt19937& rng, const Pose2& z, double sigma_m, double sigma_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Pose2(z.x_m + sigma_m * n(rng), z.y_m + sigma_m * n(rng),
               WrapAngle(z.theta_rad + sigma_rad * n(rng)));
}

struct NoiseModel {
  double odometry_sigma_m = 0.05;
  double odometry_sigma_rad = 0.01;
  double loop_sigma_m = 0.1;
  double loop_sigma_rad = 0.02;
  // Exact measurements; information still from the sigmas above.
  bool noise_free = false;
};

// Adds robot `robot` with nodes at its dead-reckoned odometry (in a frame where its first pose is
// the identity) and noisy odometry edges.
inline void AddRobotWithOdometry(PoseGraph& graph, std::mt19937& rng, uint32_t robot,
                                 const std::vector<Pose2>& truth, const NoiseModel& noise) {
  Pose2 dead_reckoned;
  if (!graph.AddNode({robot, 0}, dead_reckoned).ok()) std::abort();
  const Eigen::Matrix3d info =
      DiagonalInformation(noise.odometry_sigma_m, noise.odometry_sigma_rad);
  for (uint32_t k = 1; k < truth.size(); ++k) {
    const double f = noise.noise_free ? 0.0 : 1.0;
    const Pose2 z = Perturb(rng, truth[k - 1].Between(truth[k]), f * noise.odometry_sigma_m,
                            f * noise.odometry_sigma_rad);
    dead_reckoned = dead_reckoned * z;
    if (!graph.AddNode({robot, k}, dead_reckoned).ok()) std::abort();
    if (!graph.AddEdge(EdgeKind::kOdometry, {robot, k - 1}, {robot, k}, z, info).ok()) std::abort();
  }
}

// Loop closures between poses of one robot that are within 0.1 m of each other and at least
// `min_gap` steps apart, at most one per pose.
inline size_t AddSameRobotLoopClosures(PoseGraph& graph, std::mt19937& rng, uint32_t robot,
                                       const std::vector<Pose2>& truth, const NoiseModel& noise,
                                       size_t min_gap = 10) {
  const Eigen::Matrix3d info = DiagonalInformation(noise.loop_sigma_m, noise.loop_sigma_rad);
  size_t added = 0;
  for (uint32_t k = 0; k < truth.size(); ++k) {
    for (uint32_t m = 0; m + min_gap <= k; ++m) {
      if ((truth[k].translation() - truth[m].translation()).norm() > 0.1) continue;
      const double f = noise.noise_free ? 0.0 : 1.0;
      const Pose2 z = Perturb(rng, truth[m].Between(truth[k]), f * noise.loop_sigma_m,
                              f * noise.loop_sigma_rad);
      if (!graph.AddEdge(EdgeKind::kLoopClosure, {robot, m}, {robot, k}, z, info).ok()) {
        std::abort();
      }
      ++added;
      break;
    }
  }
  return added;
}

// Largest position error of `robot`'s estimates against truth, both taken relative to the pose
// (reference_robot, 0), so the comparison does not depend on the frame.
inline double MaxRelativeError(const PoseGraph& graph, const std::vector<std::vector<Pose2>>& truth,
                               uint32_t robot, uint32_t reference_robot) {
  const Pose2 est_ref = graph.node(*graph.FindNode({reference_robot, 0})).estimate;
  const Pose2 true_ref = truth[reference_robot][0];
  double worst = 0.0;
  for (uint32_t k = 0; k < truth[robot].size(); ++k) {
    const Pose2 est = est_ref.Between(graph.node(*graph.FindNode({robot, k})).estimate);
    const Pose2 tru = true_ref.Between(truth[robot][k]);
    worst = std::max(worst, (est.translation() - tru.translation()).norm());
  }
  return worst;
}

// Laps of a 10 m square in 0.5 m steps, kPerLap poses each; node i of every lap is the same
// place with the same heading as node i of the first.
inline Pose2 SquareLapPose(int i, int per_lap = 80) {
  const double s = 0.5 * (i % per_lap);
  const int side = static_cast<int>(s / 10.0);
  const double u = s - 10.0 * side;
  const Pose2 corners[] = {Pose2(u, 0, 0), Pose2(10, u, M_PI / 2), Pose2(10 - u, 10, M_PI),
                           Pose2(0, 10 - u, -M_PI / 2)};
  return corners[side];
}

// One robot driving `laps` laps of the square with drifting odometry (a heading bias and seeded
// noise); loop closures are added by Close with the information of a typical calibrated bin.
struct SquareLaps {
  static constexpr int kPerLap = 80;
  std::vector<Pose2> truth;
  PoseGraph graph;

  SquareLaps(int laps, uint32_t seed) {
    for (int i = 0; i < laps * kPerLap; ++i) truth.push_back(SquareLapPose(i, kPerLap));
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Pose2 odo = truth.front();
    EXPECT_TRUE(graph.AddNode({0, 0}, odo).ok());
    for (size_t i = 1; i < truth.size(); ++i) {
      Pose2 inc = truth[i - 1].Between(truth[i]);
      inc.theta_rad += 0.002 + 0.001 * n(rng);
      inc.x_m += 0.005 * n(rng);
      odo = odo * inc;
      EXPECT_TRUE(graph.AddNode({0, static_cast<uint32_t>(i)}, odo).ok());
      EXPECT_TRUE(graph
                      .AddEdge(EdgeKind::kOdometry, {0, static_cast<uint32_t>(i - 1)},
                               {0, static_cast<uint32_t>(i)}, inc, DiagonalInformation(0.02, 0.01))
                      .ok());
    }
  }
  Status Close(uint32_t a, uint32_t b, const Pose2& z = Pose2::Identity()) {
    return graph.AddEdge(EdgeKind::kLoopClosure, {0, a}, {0, b}, z, DiagonalInformation(0.3, 0.1));
  }
  double MeanError(const std::vector<Pose2>& est) const {
    double sum = 0;
    for (size_t i = 0; i < est.size(); ++i)
      sum += std::hypot(est[i].x_m - truth[i].x_m, est[i].y_m - truth[i].y_m);
    return sum / static_cast<double>(est.size());
  }
};

// Optimiser options with the Cauchy loss (scale 1) on loop closures.
inline OptimizerOptions CauchyOptions() {
  OptimizerOptions o;
  o.loop_closure_loss = {LossKind::kCauchy, 1.0};
  return o;
}

}  // namespace tagfleet::slam::testing

#endif  // TAGFLEET_SLAM_GRAPH_GRAPH_TEST_UTIL_H_
