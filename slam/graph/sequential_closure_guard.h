#ifndef TAGFLEET_SLAM_GRAPH_SEQUENTIAL_CLOSURE_GUARD_H_
#define TAGFLEET_SLAM_GRAPH_SEQUENTIAL_CLOSURE_GUARD_H_

#include <span>

#include "common/status.h"
#include "slam/graph/closure_guard.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

// The closure guard applied in the order the closures arrived. Solved once over all closures from
// the odometry chain, a graph with large drift has correct and wrong closures alike far from
// their measurements, the robust solve settles between them and the χ² test after it cannot
// tell them apart. Taken in time order, each batch of closures meets a map that the earlier
// ones have already corrected, so the drift it has to absorb is what accumulated since, and a
// wrong closure stands out against it.
struct SequentialGuardOptions {
  int batches = 8;            // Equal-count batches of closures, in time order.
  ClosureGuardOptions guard;  // Bound, and rounds after each batch's solve.

  [[nodiscard]] Status Validate() const;
};

// `node_time` gives each node's time (e.g. its stamp), indexed like graph.nodes(); a closure
// arrives at the later of its two nodes' times. Empty: the node's index in its robot is used
// (robots that take inquiries at one rate). After each batch the graph of odometry, priors and
// the closures so far (minus those dropped) is solved from the previous estimate and every
// closure so far above the bound is dropped, for up to guard.max_rounds re-solves. `rounds`
// counts every solve; odometry and priors are never dropped.
[[nodiscard]] StatusOr<ClosureGuardResult> SolveWithSequentialClosureGuard(
    const PoseGraph& graph, const OptimizerOptions& options, std::span<const double> node_time = {},
    const SequentialGuardOptions& sequential = {});

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_SEQUENTIAL_CLOSURE_GUARD_H_
