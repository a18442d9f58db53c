#ifndef TAGFLEET_SLAM_GRAPH_GNC_SOLVER_H_
#define TAGFLEET_SLAM_GRAPH_GNC_SOLVER_H_

#include <vector>

#include "common/status.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

// Graduated non-convexity with the truncated-least-squares loss (GNC-TLS; Yang, Antonante,
// Tzoumas, Carlone, "Graduated Non-Convexity for Robust Spatial Perception", RA-L 2020), on loop
// closures only: odometry and priors keep weight 1 throughout.
struct GncOptions {
  // c̄² of the TLS loss min(χ², c̄²), in χ² units: the same bound as the closure guard (the 0.999
  // quantile of χ² with 3 degrees of freedom), so an inlier that follows its calibrated model
  // is cut off once in a thousand.
  double chi2_bound = 16.27;
  // μ grows by this factor per outer step (the paper uses 1.4).
  double mu_factor = 1.4;
  // Outer steps (weighted solves) at most; the schedule normally ends earlier, when every weight
  // is binary.
  int max_steps = 60;
  // A weight within this of 0 or 1 counts as decided.
  double binary_tolerance = 1e-3;
  // Levenberg–Marquardt iterations of each warm-started weighted solve.
  int inner_max_iterations = 15;

  [[nodiscard]] Status Validate() const;
};

struct GncResult {
  // The final solve: the graph without the rejected closures, with the caller's options (robust
  // losses included), started from the GNC solution. One estimate per node of the input graph.
  SolveResult solve;
  // Edge ids (into the input graph's edges()) of the rejected loop closures (TLS weight 0 at the
  // end of the schedule), and each one's χ² at the GNC solution.
  std::vector<size_t> rejected;
  std::vector<double> rejected_chi2;
  // Final weight per edge, in edges() order (1 for odometry and priors).
  std::vector<double> weights;
  int steps = 0;   // Weighted solves of the schedule.
  int solves = 0;  // Every Solve, the first and the final one included.
};

// TLS weight of a residual with χ² `chi2` at control parameter μ (the paper's closed form):
// 1 below μ/(μ+1)·c̄², 0 above (μ+1)/μ·c̄², and c̄·√(μ(μ+1)/χ²) − μ in between.
double TlsWeight(double chi2, double chi2_bound, double mu);

// Solves `graph` from its estimates with `options`, then runs the GNC-TLS schedule from that
// solution: weights from the residuals, a weighted least-squares solve, μ ← μ·mu_factor, until
// every closure weight is 0 or 1. μ starts at c̄² / (2 r²_max − c̄²), r²_max the largest closure
// χ² of the first solve (the paper's rule); nothing is rejected if r²_max ≤ c̄². The first solve
// uses the caller's robust loss rather than plain least squares so that the schedule starts near
// the inliers' solution; the weighted solves use no loss, as the paper's.
[[nodiscard]] StatusOr<GncResult> SolveWithGncTls(const PoseGraph& graph,
                                                  const OptimizerOptions& options,
                                                  const GncOptions& gnc = {});

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_GNC_SOLVER_H_
