#ifndef TAGFLEET_SLAM_GRAPH_CLOSURE_GUARD_H_
#define TAGFLEET_SLAM_GRAPH_CLOSURE_GUARD_H_

#include <vector>

#include "common/status.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

struct ClosureGuardOptions {
  // A loop closure whose error at the solution has χ² above this under its own (calibrated)
  // information is inconsistent with the rest of the graph. 16.27 is the 0.999 quantile of χ²
  // with 3 degrees of freedom: a closure that follows its calibrated model exceeds it once in a
  // thousand.
  double chi2_bound = 16.27;
  // Solves after the first; each drops the closures then above the bound and solves again.
  int max_rounds = 5;

  [[nodiscard]] Status Validate() const;
};

struct ClosureGuardResult {
  SolveResult solve;  // The last round's, one estimate per node of the input graph.
  // Edge ids (into the input graph's edges()) of the dropped loop closures, and the χ² each had
  // in the round that dropped it.
  std::vector<size_t> dropped;
  std::vector<double> dropped_chi2;
  int rounds = 0;  // Solves run.
};

// Solves `graph` (from its estimates), then checks every loop closure's residual against its
// information and re-solves without the inconsistent ones, until none is left or max_rounds.
// Robust losses down-weight a wrong closure; this removes it, so that it can neither pull the
// solution nor be counted as support. Odometry and priors are never dropped.
[[nodiscard]] StatusOr<ClosureGuardResult> SolveWithClosureGuard(
    const PoseGraph& graph, const OptimizerOptions& options, const ClosureGuardOptions& guard = {});

// χ² of every edge at `estimates` (one per node), in edges() order.
std::vector<double> EdgeChi2(const PoseGraph& graph, std::span<const Pose2> estimates);

// A copy of `graph` whose edges carry weights[i]·Ω (indexed like edges()); an edge of weight 0
// is left out (Ω·0 is not positive definite). Nodes at `estimates`, components not moved.
[[nodiscard]] StatusOr<PoseGraph> GraphWithWeights(const PoseGraph& graph,
                                                   std::span<const Pose2> estimates,
                                                   std::span<const double> weights);

// A copy of `graph` without the edges flagged in `drop` (indexed like edges()), its nodes at
// `estimates`, components not moved (the estimates already share their frames).
[[nodiscard]] StatusOr<PoseGraph> GraphWithoutEdges(const PoseGraph& graph,
                                                    std::span<const Pose2> estimates,
                                                    const std::vector<bool>& drop);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_CLOSURE_GUARD_H_
