#ifndef TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_
#define TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"

namespace tagfleet::slam {

// A Hähnel-style sensor model: per antenna, on a grid in the robot frame (x forward, y left), the
// per-trial detection rate q of a tag at that offset. An inquiry's count for a tag is modelled as
// Binomial(max_count, q): max_count trials (inventory rounds times antennas of the pair), each
// detecting with probability q. Detections and non-detections (count 0) are both evidence.
class DetectionModel {
 public:
  DetectionModel() = default;
  DetectionModel(int num_antennas, double cell_m, double half_extent_m, int max_count,
                 std::vector<std::vector<float>> rate, double far_rate);

  int num_antennas() const { return static_cast<int>(rate_.size()); }
  double cell_m() const { return cell_m_; }
  double half_extent_m() const { return half_extent_m_; }
  int cells_per_side() const { return side_; }
  int max_count() const { return max_count_; }
  double far_rate() const { return far_rate_; }
  const std::vector<float>& rate(int antenna) const { return rate_[antenna]; }
  bool empty() const { return rate_.empty(); }

  // q at a tag offset in the robot frame; far_rate outside the grid.
  double Rate(int antenna, const Eigen::Vector2d& tag_in_robot) const;
  // log P(count | q) up to the position-independent binomial coefficient.
  double LogLikelihood(int antenna, const Eigen::Vector2d& tag_in_robot, uint32_t count) const;
  // Largest distance from the robot at which some antenna's rate exceeds `min_rate`.
  double ReachM(double min_rate = 0.01) const;

 private:
  int Cell(const Eigen::Vector2d& p) const;  // -1 outside

  double cell_m_ = 0.25;
  double half_extent_m_ = 8.0;
  int side_ = 0;
  int max_count_ = 1;
  std::vector<std::vector<float>> rate_;  // [antenna][row * side + col], row along y
  // log q and log(1 - q) per cell, precomputed.
  std::vector<std::vector<float>> log_q_, log_not_q_;
  double far_rate_ = 1e-4;
};

struct DetectionModelOptions {
  double cell_m = 0.25;
  double half_extent_m = 8.0;
  // Beta prior on each cell's rate, as pseudo trials: keeps unvisited cells at prior_rate and
  // sparse cells from reading exactly 0 or 1.
  double prior_rate = 0.002;
  double prior_trials = 2.0;
  // Box blur radius in cells applied to the counts before the rate is taken.
  int smoothing_cells = 1;
};

// Learns the model from inquiries with true poses and true tag positions.
class DetectionModelTrainer {
 public:
  DetectionModelTrainer(int num_antennas, const DetectionModelOptions& options);
  // `tag_positions[k]` is the true position of tag k, or NaN if unknown; tags are taken from the
  // grid area around the robot only.
  void Add(const Pose2& robot_pose, const Fingerprint& fingerprint,
           std::span<const Eigen::Vector2d> tag_positions);
  DetectionModel Fit() const;
  int64_t num_inquiries() const { return num_inquiries_; }

 private:
  DetectionModelOptions options_;
  int side_;
  int num_antennas_;
  int64_t num_inquiries_ = 0;
  uint32_t max_count_ = 1;
  std::vector<std::vector<double>> trials_, counts_;  // per antenna per cell
  double far_trials_ = 0.0, far_counts_ = 0.0;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_
