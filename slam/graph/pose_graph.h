#ifndef TAGFLEET_SLAM_GRAPH_POSE_GRAPH_H_
#define TAGFLEET_SLAM_GRAPH_POSE_GRAPH_H_

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "slam/core/pose2.h"
#include "slam/graph/disjoint_sets.h"
#include "slam/graph/node_key.h"

namespace tagfleet::slam {

enum class EdgeKind { kOdometry, kLoopClosure, kPrior };
const char* EdgeKindName(EdgeKind kind);

struct GraphNode {
  NodeKey key;
  Pose2 estimate;  // Map frame of the node's connected component.
};

// A measurement between two nodes (odometry, loop closure) or of one node (prior; then
// to == from). Node ids index PoseGraph::nodes().
struct GraphEdge {
  EdgeKind kind = EdgeKind::kOdometry;
  size_t from = 0;
  size_t to = 0;
  // Relative edges: pose of `to` in the frame of `from`. Priors: the node's pose in the map frame.
  Pose2 measurement;
  // Ω over (x, y, theta) of the measurement, symmetric positive definite.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

// The fleet's pose graph. Nodes and edges are only ever added, one at a time, so an online
// mapper can grow it between background optimisations.
//
// Gauge: every connected component without a prior has one anchor, its smallest key, held fixed
// by the optimiser; a component with a prior is fixed by the prior instead. Robots that no edge
// links yet therefore stay separate components, each in its own frame.
class PoseGraph {
 public:
  struct Options {
    // When an edge joins two components, rigidly move the one that loses its gauge (the one
    // whose anchor is not the merged anchor, or the one without a prior) so the new edge holds
    // exactly; likewise move a component onto its first prior. File readers, whose estimates
    // already share one frame, turn this off.
    bool align_components_on_merge = true;
  };

  PoseGraph() = default;
  explicit PoseGraph(Options options) : options_(options) {}

  // Fails if the key exists or the pose is not finite. Returns the new node's id.
  [[nodiscard]] StatusOr<size_t> AddNode(const NodeKey& key, const Pose2& initial_estimate);
  // Relative edge (kOdometry or kLoopClosure). Fails on missing or equal nodes, a non-finite
  // measurement, or an information matrix that is not symmetric positive definite.
  [[nodiscard]] Status AddEdge(EdgeKind kind, const NodeKey& from, const NodeKey& to,
                               const Pose2& measurement, const Eigen::Matrix3d& information);
  [[nodiscard]] Status AddPrior(const NodeKey& key, const Pose2& measurement,
                                const Eigen::Matrix3d& information);

  size_t num_nodes() const { return nodes_.size(); }
  size_t num_edges() const { return edges_.size(); }
  size_t NumEdgesOfKind(EdgeKind kind) const;
  const std::vector<GraphNode>& nodes() const { return nodes_; }
  const std::vector<GraphEdge>& edges() const { return edges_; }
  const GraphNode& node(size_t id) const { return nodes_[id]; }
  std::optional<size_t> FindNode(const NodeKey& key) const;
  // Edge ids touching each node, in insertion order.
  const std::vector<size_t>& EdgesOf(size_t node_id) const { return incident_[node_id]; }

  void SetEstimate(size_t node_id, const Pose2& pose) { nodes_[node_id].estimate = pose; }
  // Writes estimates[i] to node i for i < estimates.size() (a solve on an older copy of the
  // graph covers a prefix of the nodes, since nodes are only appended).
  void SetEstimates(std::span<const Pose2> estimates);
  std::vector<Pose2> Estimates() const;

  // Makes this graph equal to `newer`, of which it must be an earlier state (a copy taken
  // before `newer` grew), in time linear in what was appended since plus a flat copy of the
  // per-node arrays: no per-node allocation or hashing for what both already hold, so a
  // background optimiser can refresh its copy with the live graph's lock held only briefly.
  // Returns false and changes nothing if this is not a prefix of `newer` (then copy-assign).
  bool CatchUp(const PoseGraph& newer);
  // Makes room (growing geometrically) for `nodes` more nodes and `edges` more edges, so that
  // adding or catching up that many does not reallocate: a copy can grow outside a lock and
  // then be caught up under it.
  void ReserveHeadroom(size_t nodes, size_t edges);

  // Connected components: a root id per node (equal for nodes of one component).
  size_t ComponentOf(size_t node_id) const { return sets_.Find(node_id); }
  size_t NumComponents() const { return sets_.NumSets(); }
  bool ComponentHasPrior(size_t node_id) const {
    return root_info_[ComponentOf(node_id)].priors > 0;
  }
  // The anchor of the node's component, or nullopt if a prior fixes the component's gauge.
  std::optional<size_t> AnchorOf(size_t node_id) const;
  // Anchors of all components without priors, in increasing node id.
  std::vector<size_t> Anchors() const;

 private:
  struct RootInfo {
    size_t anchor = 0;  // Node with the smallest key in the component.
    size_t priors = 0;
  };
  void TransformComponent(size_t root, const Pose2& transform);
  Status ValidateMeasurement(const Pose2& measurement, const Eigen::Matrix3d& information,
                             const std::string& what) const;

  Options options_;
  std::vector<GraphNode> nodes_;
  std::vector<GraphEdge> edges_;
  std::vector<std::vector<size_t>> incident_;
  std::unordered_map<NodeKey, size_t, NodeKeyHash> index_;
  DisjointSets sets_;
  std::vector<RootInfo> root_info_;  // Valid at component roots.
};

// Plain g2o χ² of one edge and of the whole graph at the current (or given) estimates.
double EdgeChi2(const GraphEdge& edge, std::span<const Pose2> estimates);
double TotalChi2(const PoseGraph& graph);
double TotalChi2(const PoseGraph& graph, std::span<const Pose2> estimates);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_POSE_GRAPH_H_
