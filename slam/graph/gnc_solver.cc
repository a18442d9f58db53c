#include "slam/graph/gnc_solver.h"

#include <algorithm>
#include <cmath>

#include "slam/graph/closure_guard.h"

namespace tagfleet::slam {

Status GncOptions::Validate() const {
  if (!(chi2_bound > 0.0) || !std::isfinite(chi2_bound))
    return InvalidArgumentError("GNC chi2_bound must be finite and > 0");
  if (!(mu_factor > 1.0) || !std::isfinite(mu_factor))
    return InvalidArgumentError("GNC mu_factor must be finite and > 1");
  if (max_steps < 1) return InvalidArgumentError("GNC max_steps must be >= 1");
  if (!(binary_tolerance > 0.0 && binary_tolerance < 0.5))
    return InvalidArgumentError("GNC binary_tolerance must be in (0, 0.5)");
  if (inner_max_iterations < 1)
    return InvalidArgumentError("GNC inner_max_iterations must be >= 1");
  return Status::Ok();
}

double TlsWeight(double chi2, double chi2_bound, double mu) {
  if (!std::isfinite(chi2)) return 0.0;
  if (chi2 <= mu / (mu + 1.0) * chi2_bound) return 1.0;
  if (chi2 >= (mu + 1.0) / mu * chi2_bound) return 0.0;
  return std::clamp(std::sqrt(chi2_bound * mu * (mu + 1.0) / chi2) - mu, 0.0, 1.0);
}

StatusOr<GncResult> SolveWithGncTls(const PoseGraph& graph, const OptimizerOptions& options,
                                    const GncOptions& gnc) {
  TAGFLEET_RETURN_IF_ERROR(gnc.Validate());
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  GncResult result;
  result.weights.assign(graph.num_edges(), 1.0);
  TAGFLEET_ASSIGN_OR_RETURN(result.solve, Solve(graph, options));
  result.solves = 1;
  if (!result.solve.summary.usable) return result;

  std::vector<double> chi2 = EdgeChi2(graph, result.solve.estimates);
  double max_chi2 = 0.0;
  for (size_t i = 0; i < chi2.size(); ++i)
    if (graph.edges()[i].kind == EdgeKind::kLoopClosure) max_chi2 = std::max(max_chi2, chi2[i]);
  if (!(max_chi2 > gnc.chi2_bound)) return result;

  OptimizerOptions weighted = options;
  weighted.loop_closure_loss = {LossKind::kNone, 1.0};
  weighted.max_iterations = std::min(options.max_iterations, gnc.inner_max_iterations);
  weighted.progress = nullptr;
  std::vector<Pose2> estimates = result.solve.estimates;
  // μ → 0 makes the surrogate convex (plain least squares), μ → ∞ recovers TLS.
  double mu = gnc.chi2_bound / (2.0 * max_chi2 - gnc.chi2_bound);
  for (int step = 0; step < gnc.max_steps; ++step) {
    for (size_t i = 0; i < chi2.size(); ++i)
      if (graph.edges()[i].kind == EdgeKind::kLoopClosure)
        result.weights[i] = TlsWeight(chi2[i], gnc.chi2_bound, mu);
    TAGFLEET_ASSIGN_OR_RETURN(PoseGraph g, GraphWithWeights(graph, estimates, result.weights));
    TAGFLEET_ASSIGN_OR_RETURN(SolveResult next, Solve(g, weighted));
    ++result.solves;
    ++result.steps;
    if (!next.summary.usable) break;
    estimates = std::move(next.estimates);
    chi2 = EdgeChi2(graph, estimates);
    bool binary = true;
    for (size_t i = 0; i < chi2.size() && binary; ++i) {
      if (graph.edges()[i].kind != EdgeKind::kLoopClosure) continue;
      const double w = TlsWeight(chi2[i], gnc.chi2_bound, mu);
      binary = w < gnc.binary_tolerance || w > 1.0 - gnc.binary_tolerance;
    }
    if (binary) break;
    mu *= gnc.mu_factor;
  }

  std::vector<bool> drop(graph.num_edges(), false);
  for (size_t i = 0; i < chi2.size(); ++i) {
    if (graph.edges()[i].kind != EdgeKind::kLoopClosure) continue;
    result.weights[i] = TlsWeight(chi2[i], gnc.chi2_bound, mu);
    if (result.weights[i] < 0.5) {
      drop[i] = true;
      result.rejected.push_back(i);
      result.rejected_chi2.push_back(chi2[i]);
    }
  }
  TAGFLEET_ASSIGN_OR_RETURN(PoseGraph kept, GraphWithoutEdges(graph, estimates, drop));
  TAGFLEET_ASSIGN_OR_RETURN(SolveResult final_solve, Solve(kept, options));
  ++result.solves;
  if (final_solve.summary.usable) {
    result.solve = std::move(final_solve);
  } else {
    result.solve.estimates = std::move(estimates);
  }
  return result;
}

}  // namespace tagfleet::slam
