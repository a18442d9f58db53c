#ifndef TAGFLEET_SLAM_GRAPH_INITIALIZATION_H_
#define TAGFLEET_SLAM_GRAPH_INITIALIZATION_H_

#include <optional>
#include <string_view>

#include "common/status.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

// Initial guesses for the optimiser. Every method keeps each anchor where it is, so a component
// stays in its own frame; components with priors start from their first prior.
enum class InitMethod {
  kAsGiven,           // The estimates already in the graph.
  kOdometry,          // Compose each robot's chain index → next index.
  kSpanningTree,      // Compose along a breadth-first spanning tree (g2o's initial guess).
  kOrientationFirst,  // Headings by linear least squares, then positions by linear least squares.
};

// The start the CLI and the benchmarks use: it ignores the graph's estimates and reaches every
// public benchmark's reference χ² in the fewest steps (docs/pose-graph.md).
inline constexpr InitMethod kDefaultInitMethod = InitMethod::kOrientationFirst;

// "as-given", "odometry", "spanning-tree", "orientation-first".
const char* InitMethodName(InitMethod method);
std::optional<InitMethod> ParseInitMethod(std::string_view name);

[[nodiscard]] Status Initialize(PoseGraph& graph, InitMethod method);

// Per robot, in index order: a node whose predecessor (next smaller index of the same robot)
// shares a relative edge with it gets predecessor ∘ measurement; odometry edges are preferred
// to loop closures. A node without such an edge (a robot's first pose, a gap) keeps its estimate.
void InitializeByOdometry(PoseGraph& graph);

void InitializeBySpanningTree(PoseGraph& graph);

// Two linear least-squares solves in the spirit of LAGO (Carlone et al., ICRA 2013):
// 1. headings: unwrap every measured rotation against the spanning-tree headings
//    (δᵢⱼ = θ_z + 2πk), then minimise Σ wᵢⱼ (θⱼ − θᵢ − δᵢⱼ)² with wᵢⱼ = 1 / (Ω⁻¹)_θθ;
// 2. positions: with headings fixed the g2o error is linear in positions; minimise
//    Σ (e_xy − c)ᵀ Ω_xy (e_xy − c), where c = −Ω_xy⁻¹ Ω_xyθ e_θ is the best translation error
//    given the remaining heading error.
// Neither step has local minima, so the result does not depend on the estimates in the graph.
[[nodiscard]] Status InitializeOrientationFirst(PoseGraph& graph);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_INITIALIZATION_H_
