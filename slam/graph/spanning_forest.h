#ifndef TAGFLEET_SLAM_GRAPH_SPANNING_FOREST_H_
#define TAGFLEET_SLAM_GRAPH_SPANNING_FOREST_H_

#include <cstddef>
#include <limits>
#include <vector>

#include "slam/core/pose2.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::slam {

// A breadth-first spanning tree of every connected component, as g2o's initial guess builds it
// (Dijkstra with unit edge cost). Each component's root is its anchor, or, for a component with
// priors, the node of its first prior.
struct SpanningForest {
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
  std::vector<size_t> order;        // Every node, each after its parent.
  std::vector<size_t> parent_edge;  // kNone at roots.
  std::vector<size_t> prior_edge;   // At roots of components with priors: that prior; else kNone.
};

SpanningForest BuildSpanningForest(const PoseGraph& graph);

// The child's pose from its parent's pose along a relative edge, in whichever direction the edge
// points. Angles are added without wrapping, so composing along the tree unwraps headings.
Pose2 PropagateAlongEdge(const GraphEdge& edge, size_t parent, const Pose2& parent_pose);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_SPANNING_FOREST_H_
