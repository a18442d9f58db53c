#include "slam/graph/sequential_closure_guard.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace tagfleet::slam {

Status SequentialGuardOptions::Validate() const {
  if (batches < 1) return InvalidArgumentError("sequential guard batches must be >= 1");
  return guard.Validate();
}

StatusOr<ClosureGuardResult> SolveWithSequentialClosureGuard(
    const PoseGraph& graph, const OptimizerOptions& options, std::span<const double> node_time,
    const SequentialGuardOptions& sequential) {
  TAGFLEET_RETURN_IF_ERROR(sequential.Validate());
  if (!node_time.empty() && node_time.size() != graph.num_nodes())
    return InvalidArgumentError("node_time must be empty or hold one time per node");
  auto time_of = [&](size_t n) {
    return node_time.empty() ? static_cast<double>(graph.node(n).key.index) : node_time[n];
  };
  std::vector<size_t> closures;
  for (size_t e = 0; e < graph.num_edges(); ++e)
    if (graph.edges()[e].kind == EdgeKind::kLoopClosure) closures.push_back(e);
  auto arrival = [&](size_t e) {
    return std::max(time_of(graph.edges()[e].from), time_of(graph.edges()[e].to));
  };
  std::stable_sort(closures.begin(), closures.end(),
                   [&](size_t a, size_t b) { return arrival(a) < arrival(b); });

  ClosureGuardResult result;
  result.solve.estimates = graph.Estimates();
  // Not yet arrived or dropped: left out of the next solve.
  std::vector<bool> out(graph.num_edges(), false);
  for (const size_t e : closures) out[e] = true;
  const size_t batches = std::min(closures.size(), static_cast<size_t>(sequential.batches));
  if (batches == 0) {
    TAGFLEET_ASSIGN_OR_RETURN(result.solve, Solve(graph, options));
    result.rounds = 1;
    return result;
  }
  for (size_t b = 0; b < batches; ++b) {
    const size_t begin = closures.size() * b / batches, end = closures.size() * (b + 1) / batches;
    for (size_t k = begin; k < end; ++k) out[closures[k]] = false;
    for (int round = 0; round <= sequential.guard.max_rounds; ++round) {
      TAGFLEET_ASSIGN_OR_RETURN(PoseGraph g, GraphWithoutEdges(graph, result.solve.estimates, out));
      TAGFLEET_ASSIGN_OR_RETURN(SolveResult next, Solve(g, options));
      ++result.rounds;
      if (!next.summary.usable) break;
      result.solve = std::move(next);
      if (round == sequential.guard.max_rounds) break;
      const std::vector<double> chi2 = EdgeChi2(graph, result.solve.estimates);
      size_t newly = 0;
      for (size_t k = 0; k < end; ++k) {
        const size_t e = closures[k];
        if (out[e] || chi2[e] <= sequential.guard.chi2_bound) continue;
        out[e] = true;
        result.dropped.push_back(e);
        result.dropped_chi2.push_back(chi2[e]);
        ++newly;
      }
      if (newly == 0) break;
    }
  }
  return result;
}

}  // namespace tagfleet::slam
