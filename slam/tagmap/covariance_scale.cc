#include "slam/tagmap/covariance_scale.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tagfleet::slam {
namespace {

double SquaredDistance(const CovarianceScaleSample& s, double scale) {
  const Eigen::Matrix2d cov = scale * s.scaled + s.fixed;
  if (!(cov.determinant() > 0.0)) return std::numeric_limits<double>::infinity();
  return s.error.dot(cov.inverse() * s.error);
}

// The k-th smallest (0-based) squared distance at `scale`.
double KthSquaredDistance(std::span<const CovarianceScaleSample> samples, size_t k, double scale,
                          std::vector<double>& d2) {
  d2.clear();
  for (const auto& s : samples) d2.push_back(SquaredDistance(s, scale));
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k), d2.end());
  return d2[k];
}

}  // namespace

double ChiSquare2Quantile(double coverage) { return -2.0 * std::log1p(-coverage); }

double FitCovarianceScale(std::span<const CovarianceScaleSample> samples, double coverage) {
  if (samples.empty()) return 0.0;
  const double target = ChiSquare2Quantile(coverage);
  const size_t n = samples.size();
  const size_t k = std::min(
      n - 1, static_cast<size_t>(std::max(1.0, std::ceil(coverage * static_cast<double>(n)))) - 1);
  std::vector<double> d2;
  d2.reserve(n);
  const bool closed_form = std::all_of(samples.begin(), samples.end(),
                                       [](const auto& s) { return s.fixed.isZero(0.0); });
  if (closed_form) {
    // d²(s) = d²(1) / s for every sample.
    const double s = KthSquaredDistance(samples, k, 1.0, d2) / target;
    return std::clamp(s, kMinCovarianceScale, kMaxCovarianceScale);
  }
  // The k-th distance falls monotonically in s; bisect on log s for where it crosses the target.
  double lo = std::log(kMinCovarianceScale), hi = std::log(kMaxCovarianceScale);
  if (KthSquaredDistance(samples, k, std::exp(lo), d2) <= target) return kMinCovarianceScale;
  if (KthSquaredDistance(samples, k, std::exp(hi), d2) > target) return kMaxCovarianceScale;
  for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (KthSquaredDistance(samples, k, std::exp(mid), d2) <= target)
      hi = mid;
    else
      lo = mid;
  }
  return std::exp(hi);
}

}  // namespace tagfleet::slam
