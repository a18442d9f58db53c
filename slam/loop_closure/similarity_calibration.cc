#include "slam/loop_closure/similarity_calibration.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tagfleet::slam {
namespace {

int NumBinsFor(double bin_width) {
  assert(bin_width > 0.0 && bin_width <= 1.0);
  return static_cast<int>(std::ceil(1.0 / bin_width - 1e-9));
}

int ClampedBin(double similarity, double bin_width, int num_bins) {
  if (!(similarity > 0.0)) return 0;  // Also maps NaN to the lowest bin.
  const int b = static_cast<int>(std::floor(similarity / bin_width + 1e-12));
  return std::min(b, num_bins - 1);
}

}  // namespace

double CalibrationBin::sigma_distance_m() const {
  return std::sqrt(std::max(0.0, second_moment(0, 0) + second_moment(1, 1)));
}

double CalibrationBin::sigma_angle_rad() const {
  return std::sqrt(std::max(0.0, second_moment(2, 2)));
}

CalibrationAccumulator::CalibrationAccumulator(double bin_width) : bin_width_(bin_width) {
  const int n = NumBinsFor(bin_width);
  count_.assign(n, 0);
  sum_.assign(n, Eigen::Vector3d::Zero());
  sum_outer_.assign(n, Eigen::Matrix3d::Zero());
  agrees_.assign(n, 0);
}

int CalibrationAccumulator::BinOf(double similarity) const {
  return ClampedBin(similarity, bin_width_, num_bins());
}

void CalibrationAccumulator::Add(double similarity, const Eigen::Vector3d& delta) {
  const int b = BinOf(similarity);
  ++count_[b];
  sum_[b] += delta;
  sum_outer_[b].noalias() += delta * delta.transpose();
  if (std::abs(delta.z()) < 0.5 * M_PI) ++agrees_[b];
}

void CalibrationAccumulator::Merge(const CalibrationAccumulator& other) {
  assert(other.num_bins() == num_bins());
  for (int b = 0; b < num_bins(); ++b) {
    count_[b] += other.count_[b];
    sum_[b] += other.sum_[b];
    sum_outer_[b] += other.sum_outer_[b];
    agrees_[b] += other.agrees_[b];
  }
}

SimilarityCalibration SimilarityCalibration::Fit(const CalibrationAccumulator& acc,
                                                 const CalibrationOptions& options, bool mirrored) {
  const int n = acc.num_bins();
  std::vector<CalibrationBin> bins(n);
  for (int b = 0; b < n; ++b) {
    CalibrationBin& bin = bins[b];
    bin.lo = b * acc.bin_width();
    bin.hi = std::min(1.0, (b + 1) * acc.bin_width());
    bin.count = acc.count(b);
    bin.heading_agrees = acc.heading_agrees(b);

    // Grow [lo_b, hi_b] around b, lower neighbour first, until enough pairs are pooled.
    int lo_b = b, hi_b = b;
    int64_t pooled = acc.count(b);
    while (pooled < options.min_pairs_per_bin && (lo_b > 0 || hi_b < n - 1)) {
      if (lo_b > 0) {
        --lo_b;
        pooled += acc.count(lo_b);
      } else {
        ++hi_b;
        pooled += acc.count(hi_b);
      }
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    for (int k = lo_b; k <= hi_b; ++k) {
      sum += acc.sum(k);
      outer += acc.sum_outer(k);
    }
    bin.pooled_count = pooled;
    bin.merged = lo_b != b || hi_b != b;
    bin.pooled_lo = lo_b * acc.bin_width();
    bin.pooled_hi = std::min(1.0, (hi_b + 1) * acc.bin_width());
    bin.usable = pooled >= options.min_pairs_per_bin;
    if (pooled > 0) {
      bin.mean = sum / static_cast<double>(pooled);
      bin.second_moment = outer / static_cast<double>(pooled);
    }
  }
  return SimilarityCalibration(std::move(bins), options.min_sigma_m, options.min_sigma_rad,
                               mirrored);
}

int SimilarityCalibration::BinOf(double similarity) const {
  if (bins_.empty()) return -1;
  const double width = bins_.front().hi - bins_.front().lo;
  return ClampedBin(similarity, width, static_cast<int>(bins_.size()));
}

std::optional<Eigen::Matrix3d> SimilarityCalibration::CovarianceFor(double similarity) const {
  const int b = BinOf(similarity);
  if (b < 0 || !bins_[b].usable) return std::nullopt;
  Eigen::Matrix3d cov = bins_[b].second_moment;
  cov(0, 0) += min_sigma_m_ * min_sigma_m_;
  cov(1, 1) += min_sigma_m_ * min_sigma_m_;
  cov(2, 2) += min_sigma_rad_ * min_sigma_rad_;
  return cov;
}

std::optional<ClosureConstraint> SimilarityCalibration::ConstraintFor(double similarity) const {
  const auto second_moment = CovarianceFor(similarity);
  if (!second_moment) return std::nullopt;
  ClosureConstraint c;
  c.covariance = *second_moment;
  if (mirrored_) {
    const CalibrationBin& bin = bins_[BinOf(similarity)];
    // E[(d - m)(d - m)^T] = E[d d^T] - m m^T for m = (mean x, mean y, 0); the floors stay.
    const Eigen::Vector3d m(bin.mean.x(), bin.mean.y(), 0.0);
    c.covariance -= m * bin.mean.transpose() + bin.mean * m.transpose() - m * m.transpose();
    c.delta = Eigen::Vector3d(bin.mean.x(), bin.mean.y(), M_PI);
  }
  return c;
}

Eigen::Vector3d RelativeToMirrored(const Eigen::Vector3d& delta) {
  double t = std::remainder(delta.z() - M_PI, 2.0 * M_PI);
  if (t <= -M_PI) t += 2.0 * M_PI;
  return Eigen::Vector3d(delta.x(), delta.y(), t);
}

}  // namespace tagfleet::slam
