#ifndef TAGFLEET_SLAM_GRAPH_OPTIMIZER_H_
#define TAGFLEET_SLAM_GRAPH_OPTIMIZER_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/pose2.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

enum class LossKind { kNone, kHuber, kCauchy };
const char* LossKindName(LossKind kind);
std::optional<LossKind> ParseLossKind(std::string_view name);

// A robust loss ρ(s) on an edge's χ² s = eᵀΩe. `scale` is in Mahalanobis units (√χ²): Huber is
// quadratic up to an error of `scale` standard deviations, Cauchy halves the weight there.
struct RobustLoss {
  LossKind kind = LossKind::kNone;
  double scale = 1.0;
};

struct OptimizerProgress {
  int iteration = 0;
  double cost = 0.0;  // Robust cost Σρ(χ²ᵢ) after the iteration.
  double elapsed_s = 0.0;
};

struct OptimizerOptions {
  int max_iterations = 100;
  std::optional<double> max_seconds;  // Wall-clock budget of one Optimize call.
  // Odometry is never robustified: it is always present and its outliers are sensor faults that
  // a loss would only hide. Loop closures come from place recognition and can be wrong.
  RobustLoss loop_closure_loss;
  RobustLoss prior_loss;
  int num_threads = 1;
  // Ceres stops when the relative cost decrease of a step falls below this.
  double function_tolerance = 1e-6;
  // Levenberg–Marquardt starts with damping 1 / radius on the Jacobi-scaled normal equations.
  // Ceres' default (1e4) damps the soft, long-wavelength modes of a pose graph so much that the
  // last 0.1 % of χ² takes 10+ iterations; from a start near the optimum (orientation-first) an
  // almost undamped, Gauss–Newton first step converges in 3–4 (docs/pose-graph.md). A rejected
  // step still raises the damping, so poor starts stay safe.
  double initial_trust_region_radius = 1e9;
  // Called after every iteration (e.g. to print progress); may be empty.
  std::function<void(const OptimizerProgress&)> progress;

  [[nodiscard]] Status Validate() const;
};

struct OptimizerSummary {
  double initial_chi2 = 0.0;  // Plain g2o χ², no robust loss.
  double final_chi2 = 0.0;
  double initial_robust_cost = 0.0;  // Σρ(χ²ᵢ); equals χ² without robust losses.
  double final_robust_cost = 0.0;
  int iterations = 0;    // Levenberg–Marquardt steps tried, accepted or not.
  double seconds = 0.0;  // Solver wall time, problem construction included.
  bool usable = false;   // ceres::Solver::Summary::IsSolutionUsable().
  bool converged = false;
  std::string message;  // Ceres' termination message.
};

struct SolveResult {
  OptimizerSummary summary;
  std::vector<Pose2> estimates;  // One per node of the graph solved; θ wrapped.
};

// Optimises a copy of the graph's estimates (a warm start from them) and returns the new ones
// without touching the graph, so a mapper can solve outside its lock and write back after.
// Anchored nodes and nodes without edges come back unchanged. Fails only on invalid options.
[[nodiscard]] StatusOr<SolveResult> Solve(const PoseGraph& graph, const OptimizerOptions& options);

// Solve, then write the estimates back if the solution is usable.
[[nodiscard]] StatusOr<OptimizerSummary> Optimize(PoseGraph& graph,
                                                  const OptimizerOptions& options);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_OPTIMIZER_H_
