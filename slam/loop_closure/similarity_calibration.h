#ifndef TAGFLEET_SLAM_LOOP_CLOSURE_SIMILARITY_CALIBRATION_H_
#define TAGFLEET_SLAM_LOOP_CLOSURE_SIMILARITY_CALIBRATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tagfleet::slam {

// The loop-closure uncertainty model of Sect. IV-D: for pairs of training fingerprints with known
// recording poses, the displacement delta = t2v(x_i^-1 * x_j) is collected per similarity bin. A
// zero-displacement constraint (delta = 0) is added at run time, so what matters is the spread of
// delta about zero: each bin stores the second moment E[delta delta^T] (which equals the covariance
// plus mean mean^T). The mean is stored too, to show how far from zero-mean the data are.
struct CalibrationBin {
  double lo = 0.0;  // Similarity range [lo, hi); the last bin includes 1.0.
  double hi = 0.0;
  int64_t count = 0;         // Pairs that fell into this bin.
  int64_t pooled_count = 0;  // Pairs behind `second_moment` (more than count if merged).
  // Of `count`, the pairs whose true relative heading lies within pi/2 of the model's heading
  // hypothesis (0, or pi for a mirrored model): how often the hypothesis was right.
  int64_t heading_agrees = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  bool usable = false;
  // Set when this bin had fewer than min_pairs_per_bin pairs and borrowed its neighbours' pairs:
  // the [lo, hi) range whose pairs stand behind second_moment.
  bool merged = false;
  double pooled_lo = 0.0;
  double pooled_hi = 0.0;

  double sigma_distance_m() const;  // sqrt(E[dx^2 + dy^2])
  double sigma_angle_rad() const;   // sqrt(E[dtheta^2])
};

struct CalibrationOptions {
  double bin_width = 0.1;          // The paper's histogram resolution.
  int64_t min_pairs_per_bin = 30;  // Below this a bin's second moment is not trusted on its own.
  // Floors keep every covariance positive definite even where training poses coincide.
  double min_sigma_m = 0.01;
  double min_sigma_rad = 0.005;
};

// Streams (similarity, displacement) pairs into bins without storing them: training sets give
// tens of millions of pairs.
class CalibrationAccumulator {
 public:
  explicit CalibrationAccumulator(double bin_width = 0.1);
  // similarity in [0, 1]; delta = (dx, dy, dtheta) of the second pose in the first pose's frame.
  // delta's heading is taken relative to the model's hypothesis (see SimilarityCalibration).
  void Add(double similarity, const Eigen::Vector3d& delta);
  void Merge(const CalibrationAccumulator& other);
  int num_bins() const { return static_cast<int>(count_.size()); }
  double bin_width() const { return bin_width_; }
  int64_t count(int bin) const { return count_[bin]; }
  const Eigen::Vector3d& sum(int bin) const { return sum_[bin]; }
  const Eigen::Matrix3d& sum_outer(int bin) const { return sum_outer_[bin]; }
  int64_t heading_agrees(int bin) const { return agrees_[bin]; }
  int BinOf(double similarity) const;

 private:
  double bin_width_;
  std::vector<int64_t> count_;
  std::vector<Eigen::Vector3d> sum_;
  std::vector<Eigen::Matrix3d> sum_outer_;
  std::vector<int64_t> agrees_;
};

// The constraint a loop closure adds: the pose of the newer node in the older node's frame, and
// its covariance over (x, y, theta).
struct ClosureConstraint {
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

// A calibrated model for one measure and one theta_D.
class SimilarityCalibration {
 public:
  SimilarityCalibration() = default;
  SimilarityCalibration(std::vector<CalibrationBin> bins, double min_sigma_m, double min_sigma_rad,
                        bool mirrored = false)
      : bins_(std::move(bins)),
        min_sigma_m_(min_sigma_m),
        min_sigma_rad_(min_sigma_rad),
        mirrored_(mirrored) {}

  // Sparse bins (count < min_pairs_per_bin) pool the pairs of the nearest bins until they reach
  // the minimum, preferring lower-similarity neighbours (whose spread is larger, so the borrowed
  // covariance errs on the cautious side). With too few pairs overall a bin stays unusable.
  static SimilarityCalibration Fit(const CalibrationAccumulator& acc,
                                   const CalibrationOptions& options, bool mirrored = false);

  // Covariance of a zero-displacement constraint at `similarity`, or nullopt if its bin is
  // unusable. The sigma floors are applied to the diagonal.
  std::optional<Eigen::Matrix3d> CovarianceFor(double similarity) const;
  // The constraint at `similarity`, or nullopt if its bin is unusable. Same-direction models give
  // the paper's zero displacement with the second moment (CovarianceFor). A mirrored model (pairs
  // matched with the query's antennas mirrored, headings stored relative to pi) gives the bin's
  // mean translation with heading pi, and the spread about that mean: the offset between two
  // opposite passes that see the same tags depends on where the antennas look, so it is learned,
  // not assumed to be zero.
  std::optional<ClosureConstraint> ConstraintFor(double similarity) const;
  bool mirrored() const { return mirrored_; }
  const std::vector<CalibrationBin>& bins() const { return bins_; }
  // Index of the bin holding `similarity` (clamped into [0, 1]); -1 if there are no bins.
  int BinOf(double similarity) const;
  double min_sigma_m() const { return min_sigma_m_; }
  double min_sigma_rad() const { return min_sigma_rad_; }

 private:
  std::vector<CalibrationBin> bins_;
  double min_sigma_m_ = 0.01;
  double min_sigma_rad_ = 0.005;
  bool mirrored_ = false;
};

// Heading of `delta` taken relative to pi (the mirrored hypothesis), wrapped to (-pi, pi].
Eigen::Vector3d RelativeToMirrored(const Eigen::Vector3d& delta);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_LOOP_CLOSURE_SIMILARITY_CALIBRATION_H_
