#ifndef TAGFLEET_SLAM_TAGMAP_COVARIANCE_SCALE_H_
#define TAGFLEET_SLAM_TAGMAP_COVARIANCE_SCALE_H_

#include <Eigen/Core>
#include <span>

namespace tagfleet::slam {

// The chi-square(2) quantile of `coverage`: -2 ln(1 - coverage) (5.991 for 0.95), the squared
// Mahalanobis radius of a 2-D Gaussian's `coverage` ellipse.
double ChiSquare2Quantile(double coverage);

// One tag with a known true position, mapped with the covariance scale at 1: its error (truth
// minus estimate) and its covariance split into the part TagPosteriorOptions::covariance_scale
// multiplies (TagEstimate::unscaled_spread; zero for a multimodal posterior) and the rest (the
// grid's resolution, the trajectory's share, and a multimodal posterior's whole covariance).
struct CovarianceScaleSample {
  Eigen::Vector2d error = Eigen::Vector2d::Zero();
  Eigen::Matrix2d scaled = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d fixed = Eigen::Matrix2d::Zero();
};

// The smallest scale s for which a share `coverage` of the samples lie inside their ellipse of
// that coverage, i.e. error' (s scaled + fixed)^-1 error <= ChiSquare2Quantile(coverage) for
// ceil(coverage n) of them. Without fixed parts this is the closed form
// s = quantile_coverage(error' scaled^-1 error) / ChiSquare2Quantile(coverage); with them each
// squared distance falls monotonically in s and s is found by bisection. Clamped to
// [kMinCovarianceScale, kMaxCovarianceScale]; 0 without samples.
double FitCovarianceScale(std::span<const CovarianceScaleSample> samples, double coverage = 0.95);

inline constexpr double kMinCovarianceScale = 1e-4;
inline constexpr double kMaxCovarianceScale = 1e4;

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_COVARIANCE_SCALE_H_
