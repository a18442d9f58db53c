// MappingPipeline with place reduction (PlaceReductionOptions; docs/lifelong.md): a node per
// place instead of per inquiry.
//
// Every inquiry hangs off the robot's own latest node through its odometry. Once per place
// spacing of path a robot proposes a place; its detection decides whether it becomes a node,
// chained from the robot's latest node by the odometry between them, and a candidate for later
// queries. Loop closures found by any inquiry are re-expressed between the match's node and the
// query's latest node through the query's odometry since that node.
//
// Measured against re-anchoring a robot on the place it revisits, as reduced pose graphs of
// visual SLAM do: an RFID loop closure locates an inquiry only to within its calibrated spread
// (decimetres to metres, the zero-displacement assumption of Sect. IV-D), so a robot carried on
// from the matched node jumps by that much at every revisit, and its chain carries the closure's
// uncertainty twice (docs/lifelong.md has the numbers). Revisits therefore add no node of their
// own while the robot's own latest node is less than the revisit chain back.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "slam/pipeline/mapping_pipeline.h"

namespace tagfleet::slam {
namespace {

double LargestPositionSigma(const Eigen::Matrix3d& covariance) {
  return std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance.topLeftCorner<2, 2>())
                        .eigenvalues()
                        .maxCoeff()));
}

}  // namespace

UncertainPose2 ChainedOdometry(const std::vector<FingerprintHistory::Node>& nodes, uint32_t from,
                               uint32_t to, const MotionNoiseModel& model) {
  UncertainPose2 out;
  for (uint32_t i = from; i < to; ++i) {
    const Pose2 step = nodes[i].odom.Between(nodes[i + 1].odom);
    out = ComposeUncertain(out, UncertainPose2{step, OdometryCovariance(step, model)});
  }
  return out;
}

const MappingPipeline::Robot::Anchor& MappingPipeline::AnchorOf(const NodeKey& key) const {
  const auto& anchors = robots_[key.robot].anchors;
  const auto after =
      std::upper_bound(anchors.begin(), anchors.end(), key.index,
                       [](uint32_t i, const Robot::Anchor& a) { return i < a.index; });
  return *(after - 1);  // The robot's first inquiry is its first anchor.
}

double MappingPipeline::PlaceSpacing() const {
  const double s = options_.reduction.place_spacing_m;
  return s > 0.0 ? s : options_.combine.window_distance_m;
}

double MappingPipeline::RevisitChain() const {
  const double c = options_.reduction.revisit_chain_m;
  return c > 0.0 ? c : 2.0 * PlaceSpacing();
}

StatusOr<size_t> MappingPipeline::AddRelative(EdgeKind kind, size_t from, size_t to,
                                              const UncertainPose2& z) {
  const size_t id = graph_.num_edges();
  TAGFLEET_RETURN_IF_ERROR(graph_.AddEdge(kind, graph_.node(from).key, graph_.node(to).key, z.pose,
                                          z.covariance.inverse()));
  return id;
}

UncertainPose2 MappingPipeline::PoseInAnchorFrame(const NodeKey& query) const {
  const Robot::Anchor& a = robots_[query.robot].anchors.back();
  return ChainedOdometry(history_.nodes(query.robot), a.index, query.index, options_.motion);
}

Status MappingPipeline::KeepPlace(const NodeKey& key) {
  Robot& robot = robots_[key.robot];
  const UncertainPose2 p = PoseInAnchorFrame(key);
  const size_t from = robot.anchors.back().node;
  TAGFLEET_ASSIGN_OR_RETURN(const size_t added,
                            graph_.AddNode(key, graph_.node(from).estimate * p.pose));
  TAGFLEET_RETURN_IF_ERROR(AddRelative(EdgeKind::kOdometry, from, added, p).status());
  robot.graph_ids.push_back(added);
  robot.anchors.push_back({key.index, added});
  return Status::Ok();
}

Status MappingPipeline::ProcessInquiryReduced(uint32_t robot_id, const NodeKey& key,
                                              const Pose2& odom) {
  Robot& robot = RobotState(robot_id);
  const FingerprintHistory::Node& node = history_.node(key);
  ++stats_.inquiries;
  if (robot.anchors.empty()) {
    // The robot's first inquiry is its first place.
    Pose2 initial = odom;
    std::optional<Pose2> start_prior;
    if (robot.start_pose) {
      start_prior = *robot.start_pose * robot.odometry.poses.front().Between(odom);
      initial = *start_prior;
    }
    TAGFLEET_ASSIGN_OR_RETURN(const size_t added, graph_.AddNode(key, initial));
    robot.graph_ids.push_back(added);
    robot.anchors.push_back({key.index, added});
    robot.last_proposal_path_m = node.path_m;
    if (start_prior)
      TAGFLEET_RETURN_IF_ERROR(graph_.AddPrior(key, *start_prior, robot.start_information));
    robot.proposals.push_back(key.index);  // Becomes a candidate after its detection.
  } else if (node.path_m - robot.last_proposal_path_m >= PlaceSpacing()) {
    robot.last_proposal_path_m = node.path_m;
    robot.proposals.push_back(key.index);
  }
  const bool proposes = !robot.proposals.empty() && robot.proposals.back() == key.index;
  if (node.combined) ++stats_.combined;
  if (!node.combined && !proposes) {
    ++stats_.condensed;
    return Status::Ok();
  }
  if (defer_detection_) {
    pending_detections_.push_back(key);
    return Status::Ok();
  }
  return DetectReduced(key);
}

Status MappingPipeline::DetectReduced(const NodeKey& query) {
  Robot& robot = robots_[query.robot];
  const FingerprintHistory::Node& node = history_.node(query);
  const bool proposes = !robot.proposals.empty() && robot.proposals.front() == query.index;
  if (proposes) robot.proposals.pop_front();
  const bool first = robot.anchors.size() == 1 && robot.anchors.front().index == query.index;

  const std::optional<FoundClosure> found =
      node.combined ? FindClosure(query) : std::optional<FoundClosure>();
  // The closure: match^-1 * query = z (the constraint's delta, from the match to the query).
  std::optional<UncertainPose2> z;
  if (found)
    z = UncertainPose2{Pose2::FromVector(found->constraint.delta), found->constraint.covariance};
  const auto& nodes = history_.nodes(query.robot);
  const bool localises = proposes && !first && z &&
                         LargestPositionSigma(z->covariance) <= 0.5 * PlaceSpacing() &&
                         node.path_m - nodes[robot.anchors.back().index].path_m < RevisitChain();
  const bool keeps = proposes && !first && !localises;
  if (keeps) TAGFLEET_RETURN_IF_ERROR(KeepPlace(query));
  if (!keeps && !first) ++stats_.condensed;

  if (found) {
    // The query's latest node a with its pose p there, the match's node b (its own, or the one
    // it hangs off) with its pose q there: b^-1 * a = q * z * p^-1.
    const NodeKey& match = found->match.key;
    const Robot::Anchor& a = robot.anchors.back();
    const UncertainPose2 p = PoseInAnchorFrame(query);
    const Robot::Anchor& b = AnchorOf(match);
    const UncertainPose2 q =
        ChainedOdometry(history_.nodes(match.robot), b.index, match.index, options_.motion);
    size_t edge = LoopClosureRecord::kNoEdge;
    if (a.node != b.node) {
      TAGFLEET_ASSIGN_OR_RETURN(
          edge, AddRelative(EdgeKind::kLoopClosure, b.node, a.node,
                            ComposeUncertain(ComposeUncertain(q, *z), InverseUncertain(p))));
    }
    RecordClosure(query, *found, edge, localises);
  }
  if (keeps || first) {
    history_.MakeCandidate(query);
    if (node.combined)
      robot.place_windows.emplace_back(query.index,
                                       static_cast<uint32_t>(node.combined->oldest_seq));
  }
  DropUnneededReads(query);
  return Status::Ok();
}

void MappingPipeline::DropUnneededReads(const NodeKey& query) {
  const FingerprintHistory::Node& node = history_.node(query);
  if (!node.combined || !options_.reduction.drop_reads) return;
  Robot& robot = robots_[query.robot];
  const uint32_t end = static_cast<uint32_t>(node.combined->oldest_seq);
  const bool windows_needed = options_.measure == SimilarityMeasure::kTerm;
  const auto& anchors = robot.anchors;
  const auto& windows = robot.place_windows;
  // Both lists are in increasing index, and so are the windows' starts: walk them along.
  auto place = std::lower_bound(anchors.begin(), anchors.end(), robot.reads_dropped_before,
                                [](const Robot::Anchor& a, uint32_t i) { return a.index < i; });
  auto window = std::lower_bound(
      windows.begin(), windows.end(), robot.reads_dropped_before,
      [](const std::pair<uint32_t, uint32_t>& w, uint32_t i) { return w.first < i; });
  for (uint32_t i = robot.reads_dropped_before; i < end; ++i) {
    while (place != anchors.end() && place->index < i) ++place;
    if (place != anchors.end() && place->index == i) continue;  // A place: a candidate.
    if (windows_needed) {
      // The first window ending at or after i starts earliest of those that could cover it.
      while (window != windows.end() && window->first < i) ++window;
      if (window != windows.end() && window->second <= i) continue;
    }
    history_.DropReads({query.robot, i});
  }
  robot.reads_dropped_before = std::max(robot.reads_dropped_before, end);
}

template <typename PoseOf>
std::vector<StampedPose> MappingPipeline::PosesAt(uint32_t id, uint32_t from,
                                                  const PoseOf& pose_of) const {
  std::vector<StampedPose> out;
  if (id >= robots_.size()) return out;
  const auto& nodes = history_.nodes(id);
  const std::string& name = history_.robots()[id];
  if (!place_reduction()) {
    for (uint32_t i = from; i < nodes.size(); ++i)
      if (const std::optional<Pose2> pose = pose_of(NodeKey{id, i}))
        out.push_back({name, nodes[i].stamp_s, *pose});
    return out;
  }
  const auto& anchors = robots_[id].anchors;
  auto anchored = [&](const Robot::Anchor& a) { return pose_of(graph_.node(a.node).key); };
  out.reserve(nodes.size() - std::min<size_t>(from, nodes.size()));
  size_t k = 0;
  if (!anchors.empty()) {
    const auto after =
        std::upper_bound(anchors.begin(), anchors.end(), from,
                         [](uint32_t i, const Robot::Anchor& a) { return i < a.index; });
    if (after != anchors.begin()) k = static_cast<size_t>(after - anchors.begin()) - 1;
  }
  std::optional<Pose2> here = anchors.empty() ? std::nullopt : anchored(anchors[k]);
  std::optional<Pose2> next = k + 1 < anchors.size() ? anchored(anchors[k + 1]) : std::nullopt;
  for (uint32_t i = from; i < nodes.size(); ++i) {
    while (k + 1 < anchors.size() && anchors[k + 1].index <= i) {
      ++k;
      here = next;
      next = k + 1 < anchors.size() ? anchored(anchors[k + 1]) : std::nullopt;
    }
    if (anchors.empty() || anchors[k].index > i || !here) continue;
    const Robot::Anchor& a = anchors[k];
    Pose2 pose = *here * nodes[a.index].odom.Between(nodes[i].odom);
    if (next && i > a.index) {
      // Between two anchors the odometry is bent so that both hold, in proportion to the path:
      // what a chain of relaxed odometry edges does between two constrained nodes.
      const Robot::Anchor& b = anchors[k + 1];
      const Pose2 back = *next * nodes[b.index].odom.Between(nodes[i].odom);
      const double span = nodes[b.index].path_m - nodes[a.index].path_m;
      const double w = span > 0.0 ? (nodes[i].path_m - nodes[a.index].path_m) / span
                                  : static_cast<double>(i - a.index) / (b.index - a.index);
      pose = Interpolate(pose, back, std::clamp(w, 0.0, 1.0));
    }
    out.push_back({name, nodes[i].stamp_s, pose});
  }
  return out;
}

std::vector<StampedPose> MappingPipeline::InquiryPoses(uint32_t id, const PoseGraph& graph,
                                                       std::span<const Pose2> estimates,
                                                       uint32_t from) const {
  return PosesAt(id, from, [&](const NodeKey& key) -> std::optional<Pose2> {
    const auto n = graph.FindNode(key);
    if (!n || *n >= estimates.size()) return std::nullopt;
    return estimates[*n];
  });
}

std::vector<StampedPose> MappingPipeline::Estimates(uint32_t id, uint32_t from) const {
  return PosesAt(id, from, [&](const NodeKey& key) -> std::optional<Pose2> {
    const auto n = graph_.FindNode(key);
    if (!n) return std::nullopt;
    return graph_.node(*n).estimate;
  });
}

}  // namespace tagfleet::slam
