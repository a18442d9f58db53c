#include "slam/eval/error_stats.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::slam {

ErrorStats ComputeErrorStats(std::span<const double> residuals_m,
                             std::span<const double> heading_residuals_rad) {
  ErrorStats stats;
  stats.num_nodes = residuals_m.size();
  if (residuals_m.empty()) return stats;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (double r : residuals_m) {
    sum += r;
    sum_sq += r * r;
    stats.max_m = std::max(stats.max_m, r);
  }
  const double n = static_cast<double>(residuals_m.size());
  stats.mean_m = sum / n;
  stats.rmse_m = std::sqrt(sum_sq / n);
  double heading_sum = 0.0;
  for (double h : heading_residuals_rad) heading_sum += std::abs(h);
  if (!heading_residuals_rad.empty()) {
    stats.heading_mean_abs_rad = heading_sum / static_cast<double>(heading_residuals_rad.size());
  }
  return stats;
}

}  // namespace tagfleet::slam
