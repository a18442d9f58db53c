#include "slam/graph/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "slam/graph/edge_error.h"

namespace tagfleet::slam {
namespace {

bool IsFinite(const Pose2& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad);
}

// Validation tolerates rounding-level asymmetry; the stored matrix is exactly symmetric.
Eigen::Matrix3d Symmetrized(const Eigen::Matrix3d& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

const char* EdgeKindName(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kOdometry:
      return "odometry";
    case EdgeKind::kLoopClosure:
      return "loop-closure";
    case EdgeKind::kPrior:
      return "prior";
  }
  return "unknown";
}

StatusOr<size_t> PoseGraph::AddNode(const NodeKey& key, const Pose2& initial_estimate) {
  if (index_.contains(key)) return InvalidArgumentError("duplicate node: " + key.ToString());
  if (!IsFinite(initial_estimate)) {
    return InvalidArgumentError("initial estimate of " + key.ToString() + " is not finite");
  }
  const size_t id = nodes_.size();
  nodes_.push_back({key, initial_estimate});
  incident_.emplace_back();
  index_.emplace(key, id);
  sets_.Add();
  root_info_.push_back({id, 0});
  return id;
}

Status PoseGraph::ValidateMeasurement(const Pose2& measurement, const Eigen::Matrix3d& information,
                                      const std::string& what) const {
  if (!IsFinite(measurement)) return InvalidArgumentError(what + ": measurement is not finite");
  if (!IsSymmetricPositiveDefinite(information)) {
    return InvalidArgumentError(what + ": information matrix is not symmetric positive definite");
  }
  return Status::Ok();
}

Status PoseGraph::AddEdge(EdgeKind kind, const NodeKey& from, const NodeKey& to,
                          const Pose2& measurement, const Eigen::Matrix3d& information) {
  const std::string what =
      std::string(EdgeKindName(kind)) + " edge from " + from.ToString() + " to " + to.ToString();
  if (kind == EdgeKind::kPrior) return InvalidArgumentError(what + ": use AddPrior for priors");
  const auto a = FindNode(from);
  if (!a) return NotFoundError(what + ": no node " + from.ToString());
  const auto b = FindNode(to);
  if (!b) return NotFoundError(what + ": no node " + to.ToString());
  if (*a == *b) return InvalidArgumentError(what + ": an edge needs two different nodes");
  TAGFLEET_RETURN_IF_ERROR(ValidateMeasurement(measurement, information, what));

  const size_t root_a = sets_.Find(*a), root_b = sets_.Find(*b);
  if (root_a != root_b) {
    const RootInfo info_a = root_info_[root_a], info_b = root_info_[root_b];
    const bool a_keeps_anchor = nodes_[info_a.anchor].key < nodes_[info_b.anchor].key;
    if (options_.align_components_on_merge && !(info_a.priors > 0 && info_b.priors > 0)) {
      const bool move_b = info_a.priors > 0 || (info_b.priors == 0 && a_keeps_anchor);
      const Pose2& xa = nodes_[*a].estimate;
      const Pose2& xb = nodes_[*b].estimate;
      if (move_b) {
        TransformComponent(root_b, xa * measurement * xb.Inverse());
      } else {
        TransformComponent(root_a, xb * measurement.Inverse() * xa.Inverse());
      }
    }
    const size_t root = sets_.Union(root_a, root_b);
    root_info_[root] = {a_keeps_anchor ? info_a.anchor : info_b.anchor,
                        info_a.priors + info_b.priors};
  }
  incident_[*a].push_back(edges_.size());
  incident_[*b].push_back(edges_.size());
  edges_.push_back({kind, *a, *b, measurement, Symmetrized(information)});
  return Status::Ok();
}

Status PoseGraph::AddPrior(const NodeKey& key, const Pose2& measurement,
                           const Eigen::Matrix3d& information) {
  const std::string what = "prior on " + key.ToString();
  const auto a = FindNode(key);
  if (!a) return NotFoundError(what + ": no such node");
  TAGFLEET_RETURN_IF_ERROR(ValidateMeasurement(measurement, information, what));
  const size_t root = sets_.Find(*a);
  if (options_.align_components_on_merge && root_info_[root].priors == 0) {
    TransformComponent(root, measurement * nodes_[*a].estimate.Inverse());
  }
  ++root_info_[root].priors;
  incident_[*a].push_back(edges_.size());
  edges_.push_back({EdgeKind::kPrior, *a, *a, measurement, Symmetrized(information)});
  return Status::Ok();
}

void PoseGraph::TransformComponent(size_t root, const Pose2& transform) {
  // A singleton is its own root. Every node a mapper adds joins its robot's component as one,
  // and the scan over all nodes below made each addition O(nodes).
  if (sets_.SetSize(root) == 1) {
    nodes_[root].estimate = transform * nodes_[root].estimate;
    return;
  }
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (sets_.Find(i) == root) nodes_[i].estimate = transform * nodes_[i].estimate;
  }
}

size_t PoseGraph::NumEdgesOfKind(EdgeKind kind) const {
  size_t n = 0;
  for (const GraphEdge& e : edges_) n += e.kind == kind;
  return n;
}

std::optional<size_t> PoseGraph::FindNode(const NodeKey& key) const {
  const auto it = index_.find(key);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

void PoseGraph::SetEstimates(std::span<const Pose2> estimates) {
  const size_t n = std::min(estimates.size(), nodes_.size());
  for (size_t i = 0; i < n; ++i) nodes_[i].estimate = estimates[i];
}

std::vector<Pose2> PoseGraph::Estimates() const {
  std::vector<Pose2> out;
  out.reserve(nodes_.size());
  for (const GraphNode& n : nodes_) out.push_back(n.estimate);
  return out;
}

bool PoseGraph::CatchUp(const PoseGraph& newer) {
  const size_t old_nodes = nodes_.size(), old_edges = edges_.size();
  if (old_nodes > newer.nodes_.size() || old_edges > newer.edges_.size()) return false;
  if (options_.align_components_on_merge != newer.options_.align_components_on_merge) return false;
  // Nodes and edges are never removed or reordered, so comparing the last of each catches a
  // graph that is not a later state of this one in the usual cases; it is no proof (a caller
  // that may have rebuilt the graph tracks that itself, as MapperCore does).
  if (old_nodes > 0 && !(nodes_.back().key == newer.nodes_[old_nodes - 1].key)) return false;
  if (old_edges > 0) {
    const GraphEdge& a = edges_.back();
    const GraphEdge& b = newer.edges_[old_edges - 1];
    if (a.kind != b.kind || a.from != b.from || a.to != b.to) return false;
  }
  // Estimates of old nodes change (solutions, merges), so all of them are taken over.
  nodes_.assign(newer.nodes_.begin(), newer.nodes_.end());
  edges_.insert(edges_.end(), newer.edges_.begin() + static_cast<std::ptrdiff_t>(old_edges),
                newer.edges_.end());
  incident_.resize(nodes_.size());
  // Edge ids grow with insertion, so appending in id order reproduces `newer`'s lists.
  for (size_t e = old_edges; e < edges_.size(); ++e) {
    const GraphEdge& edge = edges_[e];
    incident_[edge.from].push_back(e);
    if (edge.to != edge.from) incident_[edge.to].push_back(e);
  }
  for (size_t i = old_nodes; i < nodes_.size(); ++i) index_.emplace(nodes_[i].key, i);
  sets_ = newer.sets_;
  root_info_ = newer.root_info_;
  return true;
}

void PoseGraph::ReserveHeadroom(size_t nodes, size_t edges) {
  const size_t n = nodes_.size() + nodes, e = edges_.size() + edges;
  if (nodes_.capacity() < n) {
    const size_t to = std::max(n, 2 * nodes_.capacity());
    nodes_.reserve(to);
    incident_.reserve(to);
    root_info_.reserve(to);
    sets_.Reserve(to);
    index_.reserve(to);
  }
  if (edges_.capacity() < e) edges_.reserve(std::max(e, 2 * edges_.capacity()));
}

std::optional<size_t> PoseGraph::AnchorOf(size_t node_id) const {
  const RootInfo& info = root_info_[sets_.Find(node_id)];
  if (info.priors > 0) return std::nullopt;
  return info.anchor;
}

std::vector<size_t> PoseGraph::Anchors() const {
  std::vector<size_t> anchors;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (AnchorOf(i) == i) anchors.push_back(i);
  }
  return anchors;
}

double EdgeChi2(const GraphEdge& edge, std::span<const Pose2> estimates) {
  const Eigen::Vector3d e =
      edge.kind == EdgeKind::kPrior
          ? PriorPoseError(estimates[edge.from], edge.measurement)
          : RelativePoseError(estimates[edge.from], estimates[edge.to], edge.measurement);
  return Chi2(e, edge.information);
}

double TotalChi2(const PoseGraph& graph, std::span<const Pose2> estimates) {
  double chi2 = 0.0;
  for (const GraphEdge& e : graph.edges()) chi2 += EdgeChi2(e, estimates);
  return chi2;
}

double TotalChi2(const PoseGraph& graph) {
  const std::vector<Pose2> estimates = graph.Estimates();
  return TotalChi2(graph, estimates);
}

}  // namespace tagfleet::slam
