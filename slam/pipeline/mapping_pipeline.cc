#include "slam/pipeline/mapping_pipeline.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <chrono>
#include <cmath>

#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"

namespace tagfleet::slam {

Status PlaceReductionOptions::Validate() const {
  if (!(place_spacing_m >= 0.0) || !std::isfinite(place_spacing_m))
    return InvalidArgumentError("place spacing must be finite and >= 0 m");
  if (!(revisit_chain_m >= 0.0) || !std::isfinite(revisit_chain_m))
    return InvalidArgumentError("revisit chain must be finite and >= 0 m");
  return Status::Ok();
}

Status PipelineOptions::Validate() const {
  if (!(theta_s >= 0.0 && theta_s <= 1.0))
    return InvalidArgumentError("theta_s must lie in [0, 1], got " + std::to_string(theta_s));
  if (!(exclusion_m >= 0.0) || !std::isfinite(exclusion_m))
    return InvalidArgumentError("exclusion_m must be finite and >= 0");
  if (!(motion.relaxation > 0.0) || !std::isfinite(motion.relaxation))
    return InvalidArgumentError("motion relaxation must be finite and > 0");
  TAGFLEET_RETURN_IF_ERROR(combine.Validate());
  TAGFLEET_RETURN_IF_ERROR(reduction.Validate());
  return optimizer.Validate();
}

StatusOr<std::unique_ptr<MappingPipeline>> MappingPipeline::Create(
    const PipelineOptions& options, SimilarityCalibration calibration, size_t num_antennas,
    std::unique_ptr<CandidateIndex> index) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (calibration.bins().empty()) return InvalidArgumentError("calibration has no bins");
  TAGFLEET_ASSIGN_OR_RETURN(
      auto history, FingerprintHistory::Create(options.combine, num_antennas, std::move(index)));
  return std::unique_ptr<MappingPipeline>(
      new MappingPipeline(options, std::move(calibration), std::move(history)));
}

MappingPipeline::MappingPipeline(const PipelineOptions& options, SimilarityCalibration calibration,
                                 FingerprintHistory history)
    : options_(options), calibration_(std::move(calibration)), history_(std::move(history)) {}

Status MappingPipeline::EnableMirroredMatching(AntennaMirror mirror,
                                               SimilarityCalibration mirrored) {
  if (mirror.empty()) return InvalidArgumentError("mirrored matching needs an antenna mirror");
  if (mirrored.bins().empty() || !mirrored.mirrored())
    return InvalidArgumentError("mirrored matching needs a model calibrated on mirrored pairs");
  TAGFLEET_RETURN_IF_ERROR(history_.SetMirror(std::move(mirror)));
  mirrored_calibration_ = std::move(mirrored);
  return Status::Ok();
}

MappingPipeline::Robot& MappingPipeline::RobotState(uint32_t id) {
  if (robots_.size() <= id) robots_.resize(id + 1);
  return robots_[id];
}

Status MappingPipeline::AddOdometry(const std::string& robot_name, double stamp_s,
                                    const Pose2& pose) {
  if (!std::isfinite(stamp_s) || !std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) ||
      !std::isfinite(pose.theta_rad))
    return InvalidArgumentError("odometry of " + robot_name + " is not finite");
  const uint32_t id = history_.RobotId(robot_name);
  Robot& robot = RobotState(id);
  Trajectory& odo = robot.odometry;
  if (!odo.empty() && stamp_s < odo.stamps_s.back())
    return InvalidArgumentError("odometry of " + robot_name +
                                " goes back in time at t=" + std::to_string(stamp_s));
  if (!odo.empty() && stamp_s == odo.stamps_s.back()) {
    odo.poses.back() = pose;  // A repeated stamp carries the newer reading.
  } else {
    odo.stamps_s.push_back(stamp_s);
    odo.poses.push_back(pose);
  }
  while (!robot.pending.empty() && robot.pending.front().stamp_s <= stamp_s) {
    Inquiry inquiry = std::move(robot.pending.front());
    robot.pending.pop_front();
    TAGFLEET_RETURN_IF_ERROR(ProcessInquiry(id, inquiry));
  }
  return Status::Ok();
}

Status MappingPipeline::AddInquiry(const Inquiry& inquiry) {
  if (inquiry.fingerprint.num_antennas() != history_.num_antennas())
    return InvalidArgumentError("inquiry of " + inquiry.robot +
                                " at t=" + std::to_string(inquiry.stamp_s) + " has " +
                                std::to_string(inquiry.fingerprint.num_antennas()) +
                                " antennas, expected " + std::to_string(history_.num_antennas()));
  if (!std::isfinite(inquiry.stamp_s))
    return InvalidArgumentError("inquiry of " + inquiry.robot + " has a non-finite stamp");
  const uint32_t id = history_.RobotId(inquiry.robot);
  Robot& robot = RobotState(id);
  const auto& nodes = history_.nodes(id);
  const double last_stamp = !robot.pending.empty() ? robot.pending.back().stamp_s
                            : !nodes.empty()       ? nodes.back().stamp_s
                                                   : -INFINITY;
  if (inquiry.stamp_s < last_stamp)
    return InvalidArgumentError("inquiries of " + inquiry.robot +
                                " go back in time at t=" + std::to_string(inquiry.stamp_s));
  if (robot.pending.empty() && !robot.odometry.empty() &&
      inquiry.stamp_s <= robot.odometry.stamps_s.back()) {
    return ProcessInquiry(id, inquiry);
  }
  robot.pending.push_back(inquiry);
  return Status::Ok();
}

Status MappingPipeline::Flush() {
  // Deferred queries are older than the nodes made here: the queue stays in creation order.
  TAGFLEET_RETURN_IF_ERROR(DetectPending());
  for (uint32_t id = 0; id < robots_.size(); ++id) {
    Robot& robot = robots_[id];
    if (robot.odometry.empty()) {
      if (!robot.pending.empty())
        return FailedPreconditionError("robot " + history_.robots()[id] + " has " +
                                       std::to_string(robot.pending.size()) +
                                       " inquiries but no odometry");
      continue;
    }
    while (!robot.pending.empty()) {
      Inquiry inquiry = std::move(robot.pending.front());
      robot.pending.pop_front();
      TAGFLEET_RETURN_IF_ERROR(ProcessInquiry(id, inquiry));
    }
  }
  return DetectPending();
}

Status MappingPipeline::SetDeferDetection(bool defer) {
  defer_detection_ = defer;
  return defer ? Status::Ok() : DetectPending();
}

Status MappingPipeline::DetectNext() {
  if (pending_detections_.empty()) return Status::Ok();
  const NodeKey key = pending_detections_.front();
  pending_detections_.pop_front();
  return DetectAndAddCandidate(key);
}

Status MappingPipeline::DetectPending() {
  Status first = Status::Ok();
  while (!pending_detections_.empty()) {
    const Status s = DetectNext();
    if (!s.ok() && first.ok()) first = s;
  }
  return first;
}

Status MappingPipeline::DetectAndAddCandidate(const NodeKey& query) {
  if (place_reduction()) return DetectReduced(query);
  TAGFLEET_RETURN_IF_ERROR(DetectLoopClosure(query));
  history_.MakeCandidate(query);
  return Status::Ok();
}

Status MappingPipeline::ProcessInquiry(uint32_t robot_id, const Inquiry& inquiry) {
  Robot& robot = RobotState(robot_id);
  const Pose2 odom = robot.odometry.At(inquiry.stamp_s);
  TAGFLEET_ASSIGN_OR_RETURN(auto key, history_.Add(robot_id, inquiry, odom));
  if (place_reduction()) return ProcessInquiryReduced(robot_id, key, odom);
  const auto& nodes = history_.nodes(robot_id);

  Pose2 initial = odom;
  Pose2 delta;
  std::optional<Pose2> start_prior;
  if (key.index == 0 && robot.start_pose) {
    start_prior = *robot.start_pose * robot.odometry.poses.front().Between(odom);
    initial = *start_prior;
  }
  if (key.index > 0) {
    delta = nodes[key.index - 1].odom.Between(odom);
    // New nodes continue from the corrected estimate, so online solves start near the optimum.
    initial = graph_.node(robot.graph_ids.back()).estimate * delta;
  }
  TAGFLEET_ASSIGN_OR_RETURN(auto added, graph_.AddNode(key, initial));
  robot.graph_ids.push_back(added);
  if (start_prior)
    TAGFLEET_RETURN_IF_ERROR(graph_.AddPrior(key, *start_prior, robot.start_information));
  if (key.index > 0) {
    const Eigen::Matrix3d cov = OdometryCovariance(delta, options_.motion);
    TAGFLEET_RETURN_IF_ERROR(graph_.AddEdge(EdgeKind::kOdometry, NodeKey{robot_id, key.index - 1},
                                            key, delta, cov.inverse()));
  }
  ++stats_.inquiries;
  if (nodes.back().combined) {
    ++stats_.combined;
    if (defer_detection_) {
      pending_detections_.push_back(key);
    } else {
      TAGFLEET_RETURN_IF_ERROR(DetectAndAddCandidate(key));
    }
  }
  return Status::Ok();
}

std::optional<MappingPipeline::FoundClosure> MappingPipeline::FindClosure(const NodeKey& query) {
  const auto start = std::chrono::steady_clock::now();
  const auto best =
      history_.BestMatch(query, options_.measure, options_.exclusion_m, &stats_.candidates_scored);
  stats_.detection_seconds.push_back(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (!best || best->similarity < options_.theta_s) {
    ++stats_.below_threshold;
    return std::nullopt;
  }
  const SimilarityCalibration& model = best->mirrored ? mirrored_calibration_ : calibration_;
  const auto constraint = model.ConstraintFor(best->similarity);
  if (!constraint) {
    ++stats_.unusable_bin;
    return std::nullopt;
  }
  return FoundClosure{*best, *constraint, model.BinOf(best->similarity)};
}

void MappingPipeline::RecordClosure(const NodeKey& query, const FoundClosure& found, size_t edge,
                                    bool localised) {
  LoopClosureRecord rec;
  rec.query = query;
  rec.match = found.match.key;
  rec.query_stamp_s = history_.node(query).stamp_s;
  rec.match_stamp_s = history_.node(found.match.key).stamp_s;
  rec.similarity = found.match.similarity;
  rec.bin = found.bin;
  rec.mirrored = found.match.mirrored;
  rec.edge = edge;
  rec.localised = localised;
  closures_.push_back(rec);
  ++stats_.loop_closures;
  if (rec.mirrored) ++stats_.mirrored_closures;
  if (localised) ++stats_.localised;
}

Status MappingPipeline::DetectLoopClosure(const NodeKey& query_key) {
  const std::optional<FoundClosure> found = FindClosure(query_key);
  if (!found) return Status::Ok();
  const size_t edge = graph_.num_edges();
  TAGFLEET_RETURN_IF_ERROR(graph_.AddEdge(EdgeKind::kLoopClosure, found->match.key, query_key,
                                          Pose2::FromVector(found->constraint.delta),
                                          found->constraint.covariance.inverse()));
  RecordClosure(query_key, *found, edge, false);
  return Status::Ok();
}

Status MappingPipeline::SetStartPose(const std::string& robot_name, const Pose2& pose,
                                     const Eigen::Matrix3d& information) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad))
    return InvalidArgumentError("start pose of " + robot_name + " is not finite");
  const uint32_t id = history_.RobotId(robot_name);
  Robot& robot = RobotState(id);
  if (robot.start_pose)
    return FailedPreconditionError("start pose of " + robot_name + " set twice");
  if (robot.graph_ids.empty()) {
    // Checked here rather than at the first node, so that a bad matrix fails the caller.
    if (!information.isApprox(information.transpose()) ||
        information.llt().info() != Eigen::Success)
      return InvalidArgumentError("start pose information of " + robot_name +
                                  " is not symmetric positive definite");
    robot.start_pose = pose;
    robot.start_information = information;
    return Status::Ok();
  }
  robot.start_pose = pose;
  robot.start_information = information;
  const Pose2 prior = pose * robot.odometry.poses.front().Between(history_.nodes(id).front().odom);
  return graph_.AddPrior(NodeKey{id, 0}, prior, information);
}

StatusOr<OptimizerSummary> MappingPipeline::Optimize() {
  TAGFLEET_RETURN_IF_ERROR(DetectPending());
  return slam::Optimize(graph_, options_.optimizer);
}

std::vector<StampedPose> MappingPipeline::Estimates(const std::string& robot) const {
  std::vector<StampedPose> out;
  auto id = RobotIndex(robot);
  if (!id || *id >= robots_.size()) return out;
  if (place_reduction()) return Estimates(*id);
  const auto& nodes = history_.nodes(*id);
  for (size_t i = 0; i < nodes.size(); ++i)
    out.push_back({robot, nodes[i].stamp_s, graph_.node(robots_[*id].graph_ids[i]).estimate});
  return out;
}

std::vector<StampedPose> MappingPipeline::OdometryAtNodes(const std::string& robot) const {
  std::vector<StampedPose> out;
  auto id = RobotIndex(robot);
  if (!id) return out;
  for (const auto& n : history_.nodes(*id)) out.push_back({robot, n.stamp_s, n.odom});
  return out;
}

std::optional<StampedPose> MappingPipeline::LatestEstimate(uint32_t id) const {
  if (id >= robots_.size() || history_.nodes(id).empty()) return std::nullopt;
  const auto& nodes = history_.nodes(id);
  const Robot& robot = robots_[id];
  if (!place_reduction()) {
    if (robot.graph_ids.empty()) return std::nullopt;
    return StampedPose{history_.robots()[id], nodes.back().stamp_s,
                       graph_.node(robot.graph_ids.back()).estimate};
  }
  if (robot.anchors.empty()) return std::nullopt;
  const auto& a = robot.anchors.back();
  const Pose2 pose = graph_.node(a.node).estimate * nodes[a.index].odom.Between(nodes.back().odom);
  return StampedPose{history_.robots()[id], nodes.back().stamp_s, pose};
}

bool MappingPipeline::SameFrame(const std::string& a, const std::string& b) const {
  auto ia = RobotIndex(a), ib = RobotIndex(b);
  if (!ia || !ib || *ia >= robots_.size() || *ib >= robots_.size() ||
      robots_[*ia].graph_ids.empty() || robots_[*ib].graph_ids.empty())
    return false;
  return graph_.ComponentOf(robots_[*ia].graph_ids.front()) ==
         graph_.ComponentOf(robots_[*ib].graph_ids.front());
}

}  // namespace tagfleet::slam
