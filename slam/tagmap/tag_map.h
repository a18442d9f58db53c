#ifndef TAGFLEET_SLAM_TAGMAP_TAG_MAP_H_
#define TAGFLEET_SLAM_TAGMAP_TAG_MAP_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/core/tag_change.h"
#include "slam/core/tag_state.h"
#include "slam/graph/node_key.h"
#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_passes.h"
#include "slam/tagmap/tag_posterior.h"

namespace tagfleet::slam {

struct TagMapEntry {
  TagIndex tag = 0;
  TagEstimate estimate;
  int64_t num_reads = 0;  // Inquiries that detected the tag (any antenna).
  double last_seen_s = 0.0;
  uint32_t last_robot = 0;
  // kMissing while change detection holds the tag missing (the estimate is then its last place),
  // else kUnplaced per StateOf(estimate), else kMoved once it has moved, else kPresent.
  TagState state = TagState::kPresent;
  // The estimate uses the inquiries from this fleet time on: the time of the tag's last move
  // (-infinity: all of them).
  double since_s = -std::numeric_limits<double>::infinity();
};

// When the tag map calls a tag moved, missing or appeared (docs/tag-mapping.md, "Inventory
// changes"). Passes (TagPassOptions) are the unit of evidence: a qualifying pass is one that would
// have read the tag at its place with probability >= pass_probability.
struct ChangeDetectionOptions {
  // Off by default: a map built once from all inquiries (map-tags, evaluate, calibration) has no
  // earlier state to compare with; the running mapper and `map-tags --round` turn it on.
  bool enabled = false;
  TagPassOptions passes;
  double pass_probability = 0.9;
  // Missing: this many qualifying passes since the tag's last read, none of which read it.
  // Appeared: this many qualifying passes through its place before its first read.
  int missed_passes = 3;
  // Moved: re-estimated from the reads since the first read beyond the sensor's reach of its
  // mapped place, it lies farther than this and than the sum of the two 95 % radii from it.
  double min_move_m = 1.0;
};

// TagMapOptions::max_visits of a map that runs for hours.
inline constexpr int kLifelongMaxVisits = 8;

struct TagMapOptions {
  TagPosteriorOptions posterior;
  // A node whose estimate moved less than this since its tags were last computed does not make
  // them stale.
  double moved_m = 0.05;
  double moved_rad = 0.02;
  // Inquiries made within this distance of each other see the tag through the same fading and
  // geometry, so they are not independent evidence: each observation is weighted by one over the
  // number of inquiries (of any robot, itself included) within this radius of its pose. 0 weights
  // every observation 1. 0.5 m: see docs/tag-mapping.md.
  double correlation_m = 0.5;
  ChangeDetectionOptions changes;
  // A tag's estimate uses the inquiries of its latest max_visits visits (a visit: reads of it,
  // by any robot, without a gap longer than changes.passes.gap_s) and the robots' approach to the
  // first of them, so that a round's cost over a whole shift is bounded by the place, not by the
  // hours; and an estimate follows what the latest visits see. 0 = every inquiry (the default
  // for a map built once; the running mapper and `map-tags --round` use kLifelongMaxVisits).
  int max_visits = 0;
};

// The second mapping pass (Sect. VI: "a second pass over the sensor data"): every tag's position
// posterior from all inquiries along the current trajectory estimates, detections and
// non-detections both. Incremental: after new inquiries or a re-optimisation, only tags whose
// evidence changed (a new or moved inquiry within the sensor's reach) are recomputed.
class TagMap {
 public:
  TagMap(DetectionModel model, const TagMapOptions& options);

  void AddInquiry(const NodeKey& node, double stamp_s, const Fingerprint& fingerprint,
                  const Pose2& pose);
  // The node's current estimate; only a move beyond the thresholds marks tags stale.
  void UpdatePose(const NodeKey& node, const Pose2& pose);
  // The trajectory's uncertainty at the node (TagObservation::position_var_m2, heading_var_rad2);
  // 0 until set. A change marks its tags stale.
  void SetPoseVariance(const NodeKey& node, double position_var_m2, double heading_var_rad2);
  // Recomputes stale tags; returns them (sorted). `cancelled`, if given, is asked before each
  // tag: once it returns true the remaining stale tags stay stale for the next call, so a long
  // round can be cut short (e.g. at shutdown) without losing anything. `progress`, if given, is
  // told (tags done, stale tags) before each tag and once at the end.
  std::vector<TagIndex> Recompute(
      const std::function<bool()>& cancelled = nullptr,
      const std::function<void(size_t done, size_t total)>& progress = nullptr);
  // Tags a cancelled Recompute left stale.
  size_t num_pending() const { return pending_.size(); }

  const std::unordered_map<TagIndex, TagMapEntry>& entries() const { return entries_; }
  // Every change detected so far, in detection order (TagChange::seq = position + 1).
  const std::vector<TagChange>& changes() const { return changes_; }
  size_t num_inquiries() const { return nodes_.size(); }
  const DetectionModel& model() const { return model_; }

 private:
  struct Node {
    NodeKey key;
    double stamp_s = 0.0;
    Fingerprint fingerprint;
    Pose2 pose;           // Current estimate.
    Pose2 computed_pose;  // Estimate when its tags were last computed.
    double position_var_m2 = 0.0;
    double heading_var_rad2 = 0.0;
  };
  uint32_t CountOf(const Node& n, size_t antenna, TagIndex tag) const;
  void BuildHash();
  void ComputeWeights();
  // ComputeWeights' weights counting only the given nodes (in their order).
  std::vector<double> WeightsAmong(const std::vector<size_t>& ids) const;
  template <typename F>
  void ForNodesNear(double x, double y, double radius, F&& f) const;
  // The tag's entry from the inquiries at or after since_s near those that detected it.
  TagMapEntry ComputeEntry(TagIndex tag, double since_s, std::vector<TagObservation>& obs,
                           std::vector<size_t>& members);
  // Where the tag's latest TagMapOptions::max_visits visits since since_s begin (minus the gap,
  // for the approach); -infinity when it has no more visits than that.
  double VisitWindowStart(TagIndex tag, double since_s) const;
  // The inquiries within reach of `place`, stamped in [from_s, to_s), for SplitIntoPasses.
  std::vector<PassInquiry> InquiriesNear(TagIndex tag, const Eigen::Vector2d& place, double from_s,
                                         double to_s) const;
  // The qualifying passes (ChangeDetectionOptions::pass_probability) among SplitIntoPasses.
  std::vector<TagPass> QualifyingPasses(TagIndex tag, const Eigen::Vector2d& place, double from_s,
                                        double to_s) const;
  // Change detection for one recomputed tag (tag_map_changes.cc): compares the new entry with
  // the tag's history, may re-estimate it, logs changes.
  void DetectChanges(TagIndex tag, TagMapEntry& entry, std::vector<TagObservation>& obs,
                     std::vector<size_t>& members);
  void Log(TagIndex tag, TagChangeKind kind, double detected_s, double change_s,
           const Eigen::Vector2d& old_place, const Eigen::Vector2d& new_place);

  DetectionModel model_;
  TagMapOptions options_;
  double reach_m_;
  std::vector<Node> nodes_;
  std::unordered_map<NodeKey, size_t, NodeKeyHash> node_ids_;
  std::unordered_map<TagIndex, std::vector<size_t>> detections_;  // tag -> nodes that saw it
  std::vector<size_t> changed_;    // New or moved nodes since the last Recompute.
  std::vector<TagIndex> pending_;  // Stale tags a cancelled Recompute did not reach.
  std::unordered_map<int64_t, std::vector<size_t>> hash_;
  std::unordered_map<TagIndex, TagMapEntry> entries_;
  std::vector<double> weight_;  // Per node, see TagMapOptions::correlation_m.
  std::vector<char> used_;      // ComputeEntry's scratch, all 0 between calls.
  std::vector<TagChange> changes_;
  // Per tag, what change detection remembers between rounds.
  struct History {
    size_t node_mark = 0;  // nodes_.size() when the tag was last computed.
    bool placed_once = false;
    bool moved = false;
    bool missing = false;
    double missing_change_s = 0.0;
    Eigen::Vector2d missing_place = Eigen::Vector2d::Zero();
  };
  std::unordered_map<TagIndex, History> history_;
  std::unordered_map<int64_t, std::vector<TagIndex>> tag_hash_;  // Placed tags by reach cell.
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_TAG_MAP_H_
