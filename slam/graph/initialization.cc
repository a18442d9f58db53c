#include "slam/graph/initialization.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

#include "slam/graph/spanning_forest.h"

namespace tagfleet::slam {

const char* InitMethodName(InitMethod method) {
  switch (method) {
    case InitMethod::kAsGiven:
      return "as-given";
    case InitMethod::kOdometry:
      return "odometry";
    case InitMethod::kSpanningTree:
      return "spanning-tree";
    case InitMethod::kOrientationFirst:
      return "orientation-first";
  }
  return "unknown";
}

std::optional<InitMethod> ParseInitMethod(std::string_view name) {
  for (const InitMethod m : {InitMethod::kAsGiven, InitMethod::kOdometry, InitMethod::kSpanningTree,
                             InitMethod::kOrientationFirst}) {
    if (name == InitMethodName(m)) return m;
  }
  return std::nullopt;
}

Status Initialize(PoseGraph& graph, InitMethod method) {
  switch (method) {
    case InitMethod::kAsGiven:
      return Status::Ok();
    case InitMethod::kOdometry:
      InitializeByOdometry(graph);
      return Status::Ok();
    case InitMethod::kSpanningTree:
      InitializeBySpanningTree(graph);
      return Status::Ok();
    case InitMethod::kOrientationFirst:
      return InitializeOrientationFirst(graph);
  }
  return InvalidArgumentError("unknown initialisation method");
}

void InitializeByOdometry(PoseGraph& graph) {
  std::vector<size_t> by_key(graph.num_nodes());
  for (size_t i = 0; i < by_key.size(); ++i) by_key[i] = i;
  std::sort(by_key.begin(), by_key.end(),
            [&](size_t a, size_t b) { return graph.node(a).key < graph.node(b).key; });
  for (size_t k = 1; k < by_key.size(); ++k) {
    const size_t prev = by_key[k - 1], cur = by_key[k];
    if (graph.node(prev).key.robot != graph.node(cur).key.robot) continue;
    const GraphEdge* chain = nullptr;
    for (const size_t e : graph.EdgesOf(cur)) {
      const GraphEdge& edge = graph.edges()[e];
      if (edge.kind == EdgeKind::kPrior) continue;
      if ((edge.from == prev && edge.to == cur) || (edge.from == cur && edge.to == prev)) {
        if (chain == nullptr ||
            (edge.kind == EdgeKind::kOdometry && chain->kind != EdgeKind::kOdometry)) {
          chain = &edge;
        }
      }
    }
    if (chain == nullptr) continue;
    const Pose2 pose = PropagateAlongEdge(*chain, prev, graph.node(prev).estimate);
    graph.SetEstimate(cur, Pose2(pose.x_m, pose.y_m, WrapAngle(pose.theta_rad)));
  }
}

void InitializeBySpanningTree(PoseGraph& graph) {
  const SpanningForest forest = BuildSpanningForest(graph);
  for (const size_t v : forest.order) {
    if (forest.prior_edge[v] != SpanningForest::kNone) {
      graph.SetEstimate(v, graph.edges()[forest.prior_edge[v]].measurement);
      continue;
    }
    const size_t e = forest.parent_edge[v];
    if (e == SpanningForest::kNone) continue;  // An anchor keeps its pose.
    const GraphEdge& edge = graph.edges()[e];
    const size_t parent = edge.from == v ? edge.to : edge.from;
    const Pose2 pose = PropagateAlongEdge(edge, parent, graph.node(parent).estimate);
    graph.SetEstimate(v, Pose2(pose.x_m, pose.y_m, WrapAngle(pose.theta_rad)));
  }
}

}  // namespace tagfleet::slam
