#include "slam/graph/spanning_forest.h"

#include <cmath>
#include <deque>

namespace tagfleet::slam {

SpanningForest BuildSpanningForest(const PoseGraph& graph) {
  const size_t n = graph.num_nodes();
  SpanningForest forest;
  forest.order.reserve(n);
  forest.parent_edge.assign(n, SpanningForest::kNone);
  forest.prior_edge.assign(n, SpanningForest::kNone);
  std::vector<bool> reached(n, false);
  std::vector<size_t> roots;
  for (size_t i = 0; i < n; ++i) {
    if (graph.AnchorOf(i) == i) roots.push_back(i);
  }
  std::vector<bool> component_rooted(n, false);
  const auto& edges = graph.edges();
  for (size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].kind != EdgeKind::kPrior) continue;
    const size_t root = graph.ComponentOf(edges[e].from);
    if (component_rooted[root]) continue;
    component_rooted[root] = true;
    roots.push_back(edges[e].from);
    forest.prior_edge[edges[e].from] = e;
  }
  std::deque<size_t> queue;
  for (const size_t root : roots) {
    reached[root] = true;
    queue.push_back(root);
    while (!queue.empty()) {
      const size_t u = queue.front();
      queue.pop_front();
      forest.order.push_back(u);
      for (const size_t e : graph.EdgesOf(u)) {
        const GraphEdge& edge = edges[e];
        if (edge.kind == EdgeKind::kPrior) continue;
        const size_t v = edge.from == u ? edge.to : edge.from;
        if (reached[v]) continue;
        reached[v] = true;
        forest.parent_edge[v] = e;
        queue.push_back(v);
      }
    }
  }
  return forest;
}

Pose2 PropagateAlongEdge(const GraphEdge& edge, size_t parent, const Pose2& parent_pose) {
  const Pose2& z = edge.measurement;
  const Pose2 step = edge.from == parent ? z : z.Inverse();
  const double c = std::cos(parent_pose.theta_rad), s = std::sin(parent_pose.theta_rad);
  return Pose2(parent_pose.x_m + c * step.x_m - s * step.y_m,
               parent_pose.y_m + s * step.x_m + c * step.y_m,
               parent_pose.theta_rad + (edge.from == parent ? z.theta_rad : -z.theta_rad));
}

}  // namespace tagfleet::slam
