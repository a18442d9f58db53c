#ifndef TAGFLEET_SLAM_GRAPH_PAIRWISE_CONSISTENCY_H_
#define TAGFLEET_SLAM_GRAPH_PAIRWISE_CONSISTENCY_H_

#include <cstddef>
#include <vector>

#include "common/status.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

// Pairwise consistent measurement set maximisation (PCM; Mangelson, Dominic, Eustice,
// Vasudevan, ICRA 2018) over a graph's loop closures. Two closures i = (uᵢ → vᵢ, Zᵢ) and
// j = (uⱼ → vⱼ, Zⱼ) whose ends lie on the same two odometry chains close a cycle
//   Zᵢ ∘ O(vᵢ → vⱼ) ∘ Zⱼ⁻¹ ∘ O(uⱼ → uᵢ) = identity if both are right,
// and are consistent when its Mahalanobis χ² stays under the bound. The closures kept are a
// large clique of the consistency graph (greedy, from the best-connected closures).
//
// Odometry chains exist only within one robot (and only between nodes linked by consecutive
// odometry edges), so a pair is tested only when both closures join the same two chains: two
// closures within one robot, or two closures between the same two robots. A pair without such
// a cycle (an intra-robot closure and an inter-robot one, or closures between different robot
// pairs) has no evidence either way and counts as consistent: rejecting it would split the
// inter-robot closures from the rest for lack of a test, not for a contradiction.
struct PairwiseConsistencyOptions {
  // Bound on the cycle's χ²: 0.999 quantile with 3 degrees of freedom, as the closure guard.
  double chi2_bound = 16.27;
  // Greedy clique searches, started from the closures with the most consistent partners.
  int max_seeds = 32;

  [[nodiscard]] Status Validate() const;
};

struct PairwiseConsistencyResult {
  std::vector<size_t> kept;      // Edge ids of the closures in the clique, increasing.
  std::vector<size_t> rejected;  // Edge ids of the other loop closures, increasing.
  // Per rejected closure: how many of the kept closures it was tested against and failed.
  std::vector<size_t> rejected_conflicts;
  size_t pairs_tested = 0;        // Pairs with an odometry cycle.
  size_t pairs_inconsistent = 0;  // Of those, over the bound.
};

// Covariances come from the edges' information matrices: odometry variances add along a chain,
// heading variance also spreads position over the chain's path length (first order), and the
// closures' own covariances add to the cycle's. The xy covariance of each term is taken as
// isotropic (its mean variance) so that it need not be rotated into the cycle's frame.
[[nodiscard]] StatusOr<PairwiseConsistencyResult> SelectPairwiseConsistentClosures(
    const PoseGraph& graph, const PairwiseConsistencyOptions& options = {});

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_PAIRWISE_CONSISTENCY_H_
