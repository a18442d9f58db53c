#include "slam/graph/closure_guard.h"

#include <cmath>
#include <string>

#include "slam/graph/edge_error.h"

namespace tagfleet::slam {

Status ClosureGuardOptions::Validate() const {
  if (!(chi2_bound > 0.0) || !std::isfinite(chi2_bound))
    return InvalidArgumentError("closure guard chi2_bound must be finite and > 0");
  if (max_rounds < 0) return InvalidArgumentError("closure guard max_rounds must be >= 0");
  return Status::Ok();
}

std::vector<double> EdgeChi2(const PoseGraph& graph, std::span<const Pose2> estimates) {
  std::vector<double> out;
  out.reserve(graph.num_edges());
  for (const GraphEdge& e : graph.edges()) {
    const Eigen::Vector3d err =
        e.kind == EdgeKind::kPrior
            ? PriorPoseError(estimates[e.to], e.measurement)
            : RelativePoseError(estimates[e.from], estimates[e.to], e.measurement);
    out.push_back(Chi2(err, e.information));
  }
  return out;
}

StatusOr<PoseGraph> GraphWithWeights(const PoseGraph& graph, std::span<const Pose2> estimates,
                                     std::span<const double> weights) {
  if (estimates.size() != graph.num_nodes() || weights.size() != graph.num_edges())
    return InvalidArgumentError("estimates or edge weights do not match the graph");
  PoseGraph::Options options;
  options.align_components_on_merge = false;
  PoseGraph out(options);
  for (size_t n = 0; n < graph.num_nodes(); ++n)
    TAGFLEET_RETURN_IF_ERROR(out.AddNode(graph.node(n).key, estimates[n]).status());
  for (size_t i = 0; i < graph.num_edges(); ++i) {
    if (!(weights[i] > 0.0)) continue;
    const GraphEdge& e = graph.edges()[i];
    const NodeKey to = graph.node(e.to).key;
    if (e.kind == EdgeKind::kPrior) {
      TAGFLEET_RETURN_IF_ERROR(out.AddPrior(to, e.measurement, weights[i] * e.information));
    } else {
      TAGFLEET_RETURN_IF_ERROR(out.AddEdge(e.kind, graph.node(e.from).key, to, e.measurement,
                                           weights[i] * e.information));
    }
  }
  return out;
}

StatusOr<PoseGraph> GraphWithoutEdges(const PoseGraph& graph, std::span<const Pose2> estimates,
                                      const std::vector<bool>& drop) {
  if (drop.size() != graph.num_edges())
    return InvalidArgumentError("estimates or drop flags do not match the graph");
  std::vector<double> weights(drop.size());
  for (size_t i = 0; i < drop.size(); ++i) weights[i] = drop[i] ? 0.0 : 1.0;
  return GraphWithWeights(graph, estimates, weights);
}

StatusOr<ClosureGuardResult> SolveWithClosureGuard(const PoseGraph& graph,
                                                   const OptimizerOptions& options,
                                                   const ClosureGuardOptions& guard) {
  TAGFLEET_RETURN_IF_ERROR(guard.Validate());
  ClosureGuardResult result;
  TAGFLEET_ASSIGN_OR_RETURN(result.solve, Solve(graph, options));
  result.rounds = 1;
  std::vector<bool> drop(graph.num_edges(), false);
  for (int round = 0; round < guard.max_rounds && result.solve.summary.usable; ++round) {
    const std::vector<double> chi2 = EdgeChi2(graph, result.solve.estimates);
    size_t newly = 0;
    for (size_t i = 0; i < chi2.size(); ++i) {
      if (drop[i] || graph.edges()[i].kind != EdgeKind::kLoopClosure) continue;
      if (!(chi2[i] <= guard.chi2_bound)) {
        drop[i] = true;
        result.dropped.push_back(i);
        result.dropped_chi2.push_back(chi2[i]);
        ++newly;
      }
    }
    if (newly == 0) break;
    TAGFLEET_ASSIGN_OR_RETURN(PoseGraph pruned,
                              GraphWithoutEdges(graph, result.solve.estimates, drop));
    TAGFLEET_ASSIGN_OR_RETURN(SolveResult next, Solve(pruned, options));
    ++result.rounds;
    if (!next.summary.usable) break;
    result.solve = std::move(next);
  }
  return result;
}

}  // namespace tagfleet::slam
