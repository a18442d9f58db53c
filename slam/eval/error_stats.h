#ifndef TAGFLEET_SLAM_EVAL_ERROR_STATS_H_
#define TAGFLEET_SLAM_EVAL_ERROR_STATS_H_

#include <cstddef>
#include <span>

namespace tagfleet::slam {

// Summary of per-node residuals after alignment.
struct ErrorStats {
  size_t num_nodes = 0;
  // Mean Cartesian residual per node: the metric of the paper (Sec. V).
  double mean_m = 0.0;
  double rmse_m = 0.0;
  double max_m = 0.0;
  // Mean absolute heading residual (wrapped to (-pi, pi]).
  double heading_mean_abs_rad = 0.0;
};

// All zero for empty input. `heading_residuals_rad` is empty or as long as `residuals_m`.
ErrorStats ComputeErrorStats(std::span<const double> residuals_m,
                             std::span<const double> heading_residuals_rad);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_EVAL_ERROR_STATS_H_
