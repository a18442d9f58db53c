#ifndef TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_
#define TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"

namespace tagfleet::slam {

// A Hähnel-style sensor model: per antenna, on a grid in the robot frame (x forward, y left), the
// per-trial detection rate q of a tag at that offset. An inquiry's count for a tag is modelled as
// BetaBinomial(max_count, q, s): max_count trials (inventory rounds times antennas of the pair)
// whose common rate varies about q as Beta(q s, (1 - q) s). The rounds of one inquiry share the
// tag's mounting, orientation and the fading at that place, so their counts are overdispersed
// against Binomial(max_count, q); s (the concentration) is fitted to the training counts and
// s = 0 means plain Binomial. Detections and non-detections (count 0) are both evidence.
class DetectionModel {
 public:
  DetectionModel() = default;
  DetectionModel(int num_antennas, double cell_m, double half_extent_m, int max_count,
                 std::vector<std::vector<float>> rate, double far_rate, double concentration = 0.0);

  int num_antennas() const { return static_cast<int>(rate_.size()); }
  double cell_m() const { return cell_m_; }
  double half_extent_m() const { return half_extent_m_; }
  int cells_per_side() const { return side_; }
  int max_count() const { return max_count_; }
  double far_rate() const { return far_rate_; }
  // Beta-binomial concentration s; 0 = Binomial.
  double concentration() const { return concentration_; }
  const std::vector<float>& rate(int antenna) const { return rate_[antenna]; }
  bool empty() const { return rate_.empty(); }

  // q at a tag offset in the robot frame; far_rate outside the grid.
  double Rate(int antenna, const Eigen::Vector2d& tag_in_robot) const;
  // log P(count | q, s) up to the position-independent binomial coefficient.
  double LogLikelihood(int antenna, const Eigen::Vector2d& tag_in_robot, uint32_t count) const;
  // log P(count) of a tag beyond the grid (the same for every antenna).
  double FarLogLikelihood(uint32_t count) const {
    return far_log_p_[std::min<uint32_t>(count, max_count_)];
  }
  // The grid cell of a tag offset in the robot frame, -1 outside; with LogLikelihoodAt, the
  // inner loop of the tag posterior (one cell lookup for every antenna and gain class, which
  // share the grid).
  int CellIndex(const Eigen::Vector2d& tag_in_robot) const {
    const double u = (tag_in_robot.x() + half_extent_m_) * inv_cell_m_;
    const double v = (tag_in_robot.y() + half_extent_m_) * inv_cell_m_;
    if (!(u >= 0.0 && v >= 0.0 && u < side_ && v < side_)) return -1;
    return static_cast<int>(v) * side_ + static_cast<int>(u);
  }
  // LogLikelihood at a cell of CellIndex (>= 0).
  float LogLikelihoodAt(int antenna, int cell, uint32_t count) const {
    return log_p_[antenna][static_cast<size_t>(cell) * (max_count_ + 1) +
                           std::min<uint32_t>(count, max_count_)];
  }
  // True if `other` has the same grid (cell size, extent), so CellIndex carries over.
  bool SameGrid(const DetectionModel& other) const {
    return other.cell_m_ == cell_m_ && other.half_extent_m_ == half_extent_m_ &&
           other.side_ == side_;
  }
  // Largest distance from the robot at which some antenna's rate exceeds `min_rate`.
  double ReachM(double min_rate = 0.01) const;

  // Tags differ in how well they read everywhere (mounting, orientation, what they are stuck
  // on), which a rate per offset averaged over tags cannot express: a weak tag looks like a far
  // one. Optionally the model carries gain classes, each a model of its own (same grid) fitted to
  // the training tags of one quantile of read strength, with prior weights; a tag's position
  // posterior then marginalises over its class.
  void SetGainClasses(std::vector<DetectionModel> classes, std::vector<double> weights);
  int num_gain_classes() const { return static_cast<int>(classes_.size()); }

  // How far from the robots' path tags lie, learned from the training set: the 99th percentile of
  // the distance from each detected training tag to the nearest inquiry pose (0 = unknown). The
  // tag posterior's path prior (TagPosteriorOptions::path_prior_m) is flat up to it.
  double path_prior_m() const { return path_prior_m_; }
  void set_path_prior_m(double m) { path_prior_m_ = m; }
  const DetectionModel& gain_class(int c) const { return classes_[c]; }
  double gain_class_weight(int c) const { return class_weights_[c]; }

  // A detection is, with probability outlier_rate, one the grid cannot place: a reflection (or a
  // read through an unmodelled path) from anywhere within the sensor's reach. Its count then has
  // the likelihood of a tag at an unknown place within reach, the mean of P(k | q) over the cells
  // within ReachM(), so LogLikelihood(k > 0) = log((1 - e) P(k | q(x)) + e P_reach(k)). The
  // mixture bounds what one detection can say against a place (a heavy tail: one reflection
  // cannot rule out the tag's true place). Non-detections keep the grid's likelihood. 0 = none
  // (calibration files written before the field). Applies to the gain classes too.
  void SetOutlierRate(double outlier_rate);
  double outlier_rate() const { return outlier_rate_; }

  // The multiplier on a unimodal tag posterior's second moment that puts 95 % of tags inside
  // their 95 % ellipse, derived from the training drive's own tags under cross-validation
  // (method::DeriveCovarianceScale; TagPosteriorOptions::covariance_scale). 0 = not derived.
  double covariance_scale() const { return covariance_scale_; }
  void set_covariance_scale(double scale) { covariance_scale_ = scale; }

 private:
  int Cell(const Eigen::Vector2d& p) const;  // -1 outside
  void BuildTables();

  double cell_m_ = 0.25;
  double inv_cell_m_ = 4.0;
  double half_extent_m_ = 8.0;
  int side_ = 0;
  int max_count_ = 1;
  std::vector<std::vector<float>> rate_;  // [antenna][row * side + col], row along y
  double far_rate_ = 1e-4;
  double concentration_ = 0.0;
  // log P(k | cell) for k = 0..max_count, per antenna, [cell * (max_count + 1) + k]; far cells.
  std::vector<std::vector<float>> log_p_;
  std::vector<float> far_log_p_;
  std::vector<DetectionModel> classes_;
  std::vector<double> class_weights_;
  double path_prior_m_ = 0.0;
  double outlier_rate_ = 0.0;
  double covariance_scale_ = 0.0;
};

// log P(k | n, q, s) of BetaBinomial(n, q s, (1 - q) s) without the binomial coefficient;
// Binomial(n, q) for s = 0.
double CountLogLikelihood(uint32_t k, int n, double q, double concentration);

struct DetectionModelOptions {
  double cell_m = 0.25;
  double half_extent_m = 8.0;
  // Beta prior on each cell's rate, as pseudo trials: keeps unvisited cells at prior_rate and
  // sparse cells from reading exactly 0 or 1.
  double prior_rate = 0.002;
  double prior_trials = 2.0;
  // Box blur radius in cells applied to the counts before the rate is taken.
  int smoothing_cells = 1;
  // Fit the beta-binomial concentration to the training counts (else plain Binomial).
  bool fit_overdispersion = true;
  // Gain classes (see DetectionModel::SetGainClasses): training tags split into this many equal
  // groups by observed / expected count under the pooled model; 1 = no classes. Three: see
  // docs/tag-mapping.md.
  int gain_classes = 3;
  // Fit DetectionModel::outlier_rate by expectation-maximisation over the training detections
  // (else 0). Off by default: on supermarket seeds 11-20 (ground truth, site-trained model) the
  // learned rate (0.016) raised the mean tag error from 0.791 to 0.801 m (docs/tag-mapping.md).
  bool fit_outlier_rate = false;
};

// The outlier rate e that maximises sum_i log((1 - e) p_i + e o_i) over detections with
// likelihood p_i under the grid and o_i under the outlier component (EM from 0.01; 0 if empty).
double FitOutlierRate(std::span<const double> grid_likelihood,
                      std::span<const double> outlier_likelihood);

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
  // One (tag, antenna) pair of an inquiry with the tag inside the grid.
  struct Sample {
    uint32_t tag;
    uint32_t cell;
    uint16_t antenna;
    uint16_t count;
  };
  // The model fitted to the samples `use` selects (all if empty).
  DetectionModel FitSamples(const std::vector<char>& use) const;
  double PathPriorM() const;
  double OutlierRate(const DetectionModel& pooled) const;

  DetectionModelOptions options_;
  int side_;
  int num_antennas_;
  int64_t num_inquiries_ = 0;
  uint32_t max_count_ = 1;
  std::vector<Sample> samples_;
  double far_trials_ = 0.0, far_counts_ = 0.0;
  // Per training tag: the nearest inquiry pose so far (squared, m²) and whether it was detected.
  std::vector<double> nearest_pose_d2_;
  std::vector<char> detected_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_DETECTION_MODEL_H_
