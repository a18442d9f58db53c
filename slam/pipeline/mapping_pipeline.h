#ifndef TAGFLEET_SLAM_PIPELINE_MAPPING_PIPELINE_H_
#define TAGFLEET_SLAM_PIPELINE_MAPPING_PIPELINE_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"
#include "slam/core/pose_covariance.h"
#include "slam/graph/optimizer.h"
#include "slam/graph/pose_graph.h"
#include "slam/loop_closure/motion_model.h"
#include "slam/loop_closure/similarity_calibration.h"
#include "slam/pipeline/candidate_index.h"
#include "slam/pipeline/fingerprint_history.h"
#include "slam/similarity/combined_fingerprint_builder.h"
#include "slam/similarity/similarity_measure.h"
#include "slam/similarity/term_similarity.h"

namespace tagfleet::slam {

// Places, not moments (docs/lifelong.md): the graph keeps a node per place rather than per
// inquiry. A robot proposes a place once per place spacing of odometry path; the proposal becomes
// a node unless a loop closure locates it within half the place spacing (the place's own extent
// along the path) of an existing place and the robot's own latest node lies less than the
// revisit chain back along its path. Every other
// inquiry hangs off the robot's nodes through its odometry.
struct PlaceReductionOptions {
  bool enabled = false;
  // 0: ϑ_D, the path a combined fingerprint summarises, so neighbouring places' windows do not
  // overlap.
  double place_spacing_m = 0.0;
  // 0: two place spacings.
  double revisit_chain_m = 0.0;
  // Free the reads of inquiries that are no candidate once no later query can need them, so
  // that memory grows by a pose record per inquiry, not by its reads. Off only to check that
  // dropping them changes nothing.
  bool drop_reads = true;

  [[nodiscard]] Status Validate() const;
};

struct PipelineOptions {
  SimilarityMeasure measure = SimilarityMeasure::kSeq;
  // ϑ_S: a loop closure is added when the best similarity reaches it (Sect. IV-B).
  double theta_s = 0.5;
  // combine.window_distance_m is ϑ_D.
  CombinedFingerprintOptions combine;
  // A robot's own fingerprints less than this far back along its odometry path are not
  // candidates: their windows overlap the query's, or they were taken a moment ago.
  double exclusion_m = 10.0;
  MotionNoiseModel motion;
  OptimizerOptions optimizer;
  PlaceReductionOptions reduction;

  [[nodiscard]] Status Validate() const;
};

// One accepted loop closure: a zero-displacement constraint between two nodes.
struct LoopClosureRecord {
  NodeKey query;  // The newer node.
  NodeKey match;  // The best-scoring earlier node.
  double query_stamp_s = 0.0;
  double match_stamp_s = 0.0;
  double similarity = 0.0;
  int bin = -1;  // Calibration bin whose covariance the constraint carries.
  // Matched with the query's antennas mirrored: the robots passed the place in opposite
  // directions, and the constraint's heading is pi (SimilarityCalibration::ConstraintFor).
  bool mirrored = false;
  // Graph edge that carries the constraint (with place reduction, re-expressed between the nodes
  // the two inquiries hang off), or kNoEdge when both hang off one node.
  size_t edge = kNoEdge;
  // With place reduction: the query proposed a place and the match's place represents it.
  bool localised = false;
  static constexpr size_t kNoEdge = static_cast<size_t>(-1);
};

struct PipelineStats {
  int64_t inquiries = 0;
  int64_t combined = 0;  // Combined fingerprints formed (queries made).
  int64_t candidates_scored = 0;
  int64_t below_threshold = 0;  // Queries whose best similarity stayed under ϑ_S.
  int64_t unusable_bin = 0;     // Matches dropped because their calibration bin is unusable.
  int64_t loop_closures = 0;
  int64_t mirrored_closures = 0;  // Of loop_closures.
  int64_t condensed = 0;          // Place reduction: inquiries without a node of their own.
  int64_t localised = 0;          // Place reduction: proposed places an existing place represents.
  std::vector<double> detection_seconds;  // Per query: candidates + scoring.
};

// The method of the paper as one object, used by the offline commands and by the mapper service:
// nodes at inquiries, odometry edges between consecutive nodes of a robot (motion model, relaxed),
// combined fingerprints per robot, loop-closure detection against every earlier fingerprint of
// every robot except the same robot's recent past, zero-displacement constraints with the
// calibrated covariance of the similarity's bin, and the pose-graph optimiser.
//
// Robots are registered by name. Each starts in its own frame (its own connected component) and
// joins another robot's frame at their first loop closure (see PoseGraph).
class MappingPipeline {
 public:
  // `num_antennas` is the antenna count every fingerprint must have. `index` may be null (an
  // in-memory inverted index is used).
  static StatusOr<std::unique_ptr<MappingPipeline>> Create(
      const PipelineOptions& options, SimilarityCalibration calibration, size_t num_antennas,
      std::unique_ptr<CandidateIndex> index = nullptr);

  // Opposite-direction matching (beyond the paper, whose places are "revisited with similar
  // orientations"): each candidate is scored as-is and with the query's antennas mirrored, and a
  // mirrored best match adds the constraint of `mirrored` (a model calibrated on mirrored pairs).
  // Before the first inquiry.
  [[nodiscard]] Status EnableMirroredMatching(AntennaMirror mirror, SimilarityCalibration mirrored);
  bool mirrored_matching() const { return !history_.mirror().empty(); }

  // Odometry of a robot in its own odom frame, in stamp order.
  [[nodiscard]] Status AddOdometry(const std::string& robot, double stamp_s, const Pose2& pose);
  // An inquiry in stamp order for its robot. It becomes a node as soon as the robot's odometry
  // reaches its stamp; until then it waits.
  [[nodiscard]] Status AddInquiry(const Inquiry& inquiry);
  // Turns every waiting inquiry into a node, with odometry held at its last sample (end of data),
  // and runs every deferred detection.
  [[nodiscard]] Status Flush();

  // Runs every deferred detection first.
  [[nodiscard]] StatusOr<OptimizerSummary> Optimize();

  // Deferred detection: a new node is added to the graph with its odometry edge at once, but its
  // loop-closure detection waits in a queue until DetectNext / DetectPending. A live mapper can
  // so publish every robot's latest pose before the expensive part. The queue runs in node
  // creation order and a fingerprint becomes a candidate only after its own detection, so each
  // query is scored against exactly the candidates it would meet inline, and the loop closures
  // found are the same as without deferral (detection reads no estimate). Estimates may differ
  // in rounding: a merge then moves a component that already holds the nodes added since.
  // Turning deferral off runs the queue first.
  [[nodiscard]] Status SetDeferDetection(bool defer);
  bool defer_detection() const { return defer_detection_; }
  size_t pending_detections() const { return pending_detections_.size(); }
  // The oldest deferred detection, if any. An error (the loop-closure edge was refused) drops the
  // query, as inline detection does; the queue goes on.
  [[nodiscard]] Status DetectNext();
  [[nodiscard]] Status DetectPending();

  // A known start in the map frame (a docking station): `pose` is the robot's map pose at its
  // first odometry sample. Its first node gets a prior there (composed with the odometry up to
  // the node's stamp) with `information`, when the node is created, or now if it exists; the
  // robot's component is then in the map frame from its first node on. At most once per robot.
  [[nodiscard]] Status SetStartPose(const std::string& robot, const Pose2& pose,
                                    const Eigen::Matrix3d& information);

  const PoseGraph& graph() const { return graph_; }
  // Writes a solution computed on a copy of graph() (it may cover a prefix of today's nodes).
  void ApplySolution(std::span<const Pose2> estimates) { graph_.SetEstimates(estimates); }

  const std::vector<std::string>& robots() const { return history_.robots(); }
  std::optional<uint32_t> RobotIndex(const std::string& robot) const {
    return history_.FindRobot(robot);
  }
  const FingerprintHistory& history() const { return history_; }
  // The robot's inquiries: stamps and current estimates (map frame of its component). With place
  // reduction an inquiry without a node of its own follows from the nodes it hangs off and its
  // odometry (InquiryPoses).
  std::vector<StampedPose> Estimates(const std::string& robot) const;
  // Per inquiry of robot `id` from index `from` on, its pose under `estimates` of `graph` (a
  // solved copy of graph() or of a prefix of it). Inquiries whose nodes `graph` or `estimates`
  // lack are left out.
  std::vector<StampedPose> InquiryPoses(uint32_t id, const PoseGraph& graph,
                                        std::span<const Pose2> estimates, uint32_t from = 0) const;
  // The same under the live graph's estimates.
  std::vector<StampedPose> Estimates(uint32_t id, uint32_t from = 0) const;
  // The robot's latest inquiry's pose, if it has one.
  std::optional<StampedPose> LatestEstimate(uint32_t id) const;
  bool place_reduction() const { return options_.reduction.enabled; }
  // The robot's nodes at their odometry poses (its own frame).
  std::vector<StampedPose> OdometryAtNodes(const std::string& robot) const;
  const std::vector<LoopClosureRecord>& loop_closures() const { return closures_; }
  const PipelineStats& stats() const { return stats_; }
  const PipelineOptions& options() const { return options_; }
  // Whether robots a and b share a connected component (one frame).
  bool SameFrame(const std::string& a, const std::string& b) const;

 private:
  struct Robot {
    Trajectory odometry;
    std::deque<Inquiry> pending;
    std::vector<size_t> graph_ids;  // Per node of the robot in history_ (full graph).
    // Place reduction: the robot's own nodes, from inquiry `index` on the one its later
    // inquiries hang off. Increasing index; the first is the robot's first inquiry.
    struct Anchor {
      uint32_t index = 0;
      size_t node = 0;
    };
    std::vector<Anchor> anchors;
    double last_proposal_path_m = 0.0;
    // Inquiries before this one have had their reads dropped where no candidate needs them.
    uint32_t reads_dropped_before = 0;
    // (place, oldest inquiry of its window) in place order: S_term scores a candidate's
    // window's reads.
    std::vector<std::pair<uint32_t, uint32_t>> place_windows;
    std::deque<uint32_t> proposals;   // Inquiries waiting for detection that propose a place.
    std::optional<Pose2> start_pose;  // SetStartPose: map pose at the first odometry sample.
    Eigen::Matrix3d start_information = Eigen::Matrix3d::Identity();
  };

  MappingPipeline(const PipelineOptions& options, SimilarityCalibration calibration,
                  FingerprintHistory history);
  Robot& RobotState(uint32_t id);
  Status ProcessInquiry(uint32_t robot_id, const Inquiry& inquiry);
  // Detection of `query`, then `query` becomes a candidate for later queries.
  Status DetectAndAddCandidate(const NodeKey& query);
  Status DetectLoopClosure(const NodeKey& query);
  // The best candidate of `query` (which has a combined fingerprint) if it passes ϑ_S and its
  // bin is usable, with its constraint; counts and times the detection either way.
  struct FoundClosure {
    FingerprintHistory::Match match;
    ClosureConstraint constraint;
    int bin = -1;
  };
  std::optional<FoundClosure> FindClosure(const NodeKey& query);
  // Records the closure found for `query`, carried by graph edge `edge`.
  void RecordClosure(const NodeKey& query, const FoundClosure& found, size_t edge, bool localised);
  // Place reduction: ProcessInquiry and detection.
  Status ProcessInquiryReduced(uint32_t robot_id, const NodeKey& key, const Pose2& odom);
  Status DetectReduced(const NodeKey& query);
  // The query's pose in the frame of the robot's latest node, with its uncertainty.
  UncertainPose2 PoseInAnchorFrame(const NodeKey& query) const;
  // Drops the reads of the robot's inquiries that no later query or candidate can need: those
  // before `query`'s window (windows only slide forward) that are no place and, under S_term,
  // in no place's window.
  void DropUnneededReads(const NodeKey& query);
  // A new node for the inquiry, chained from the robot's latest anchor.
  Status KeepPlace(const NodeKey& key);
  double PlaceSpacing() const;
  // The node an inquiry of that key hangs off (the last anchor at or before it).
  const Robot::Anchor& AnchorOf(const NodeKey& key) const;
  double RevisitChain() const;
  // Per inquiry of robot `id` from `from` on, its pose given `pose_of(key)`, a node's pose
  // (nullopt: the node is not there). Defined in place_reduction.cc, its only user.
  template <typename PoseOf>
  std::vector<StampedPose> PosesAt(uint32_t id, uint32_t from, const PoseOf& pose_of) const;
  // Adds a relative edge from `from` (graph id) to `to` with measurement and covariance.
  StatusOr<size_t> AddRelative(EdgeKind kind, size_t from, size_t to, const UncertainPose2& z);

  PipelineOptions options_;
  SimilarityCalibration calibration_;
  SimilarityCalibration mirrored_calibration_;
  FingerprintHistory history_;
  PoseGraph graph_;
  std::vector<Robot> robots_;
  std::vector<LoopClosureRecord> closures_;
  PipelineStats stats_;
  bool defer_detection_ = false;
  std::deque<NodeKey> pending_detections_;
};

// The increment's covariance summed step by step along the robot's inquiries from `from` to `to`
// (indices into `nodes`), as the full graph's chain of odometry edges would carry it.
UncertainPose2 ChainedOdometry(const std::vector<FingerprintHistory::Node>& nodes, uint32_t from,
                               uint32_t to, const MotionNoiseModel& model);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_MAPPING_PIPELINE_H_
