#ifndef TAGFLEET_SLAM_PIPELINE_FINGERPRINT_HISTORY_H_
#define TAGFLEET_SLAM_PIPELINE_FINGERPRINT_HISTORY_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/graph/node_key.h"
#include "slam/pipeline/candidate_index.h"
#include "slam/similarity/combined_fingerprint_builder.h"
#include "slam/similarity/similarity_measure.h"
#include "slam/similarity/term_similarity.h"

namespace tagfleet::slam {

// Every inquiry of every robot with its odometry pose, the combined fingerprints formed from
// them (Sect. IV-C.2), and scoring of a fingerprint against the earlier ones (Sect. IV-B). Shared
// by the mapping pipeline and by calibration, so that training pairs are formed and scored
// exactly as loop-closure candidates are at run time.
class FingerprintHistory {
 public:
  struct Node {
    double stamp_s = 0.0;
    Pose2 odom;
    double path_m = 0.0;  // Odometry path length from the robot's first inquiry.
    bool moving = false;
    Fingerprint fingerprint;
    std::vector<double> squared_norms;  // Per antenna of `fingerprint`, for S_single.
    std::optional<CombinedFingerprint> combined;
  };
  struct Match {
    NodeKey key;
    double similarity = 0.0;
  };

  // `index` may be null: an in-memory inverted index is used.
  static StatusOr<FingerprintHistory> Create(const CombinedFingerprintOptions& options,
                                             size_t num_antennas,
                                             std::unique_ptr<CandidateIndex> index = nullptr);

  // The robot's dense id, registering it on first use.
  uint32_t RobotId(const std::string& robot);
  std::optional<uint32_t> FindRobot(const std::string& robot) const;
  const std::vector<std::string>& robots() const { return names_; }

  // Appends the robot's next inquiry (stamp order) taken at odometry pose `odom`. The new node's
  // key is {robot, previous count}. The combined fingerprint, if one formed, is not yet a
  // candidate for later queries: call MakeCandidate after querying with it.
  [[nodiscard]] StatusOr<NodeKey> Add(uint32_t robot, const Inquiry& inquiry, const Pose2& odom);
  void MakeCandidate(const NodeKey& key);

  // Calls `visit(candidate, similarity)` for every candidate of `query` (which must have a
  // combined fingerprint) sharing a tag with it, except the same robot's nodes less than
  // `exclusion_m` back along its path. Returns the number of candidates scored.
  int64_t ScoreCandidates(const NodeKey& query, SimilarityMeasure measure, double exclusion_m,
                          const std::function<void(const NodeKey&, double)>& visit);
  // The best candidate (first inserted wins ties), or nullopt if there is none.
  std::optional<Match> BestMatch(const NodeKey& query, SimilarityMeasure measure,
                                 double exclusion_m, int64_t* scored = nullptr);

  const Node& node(const NodeKey& key) const { return robots_[key.robot][key.index]; }
  const std::vector<Node>& nodes(uint32_t robot) const { return robots_[robot]; }
  size_t num_antennas() const { return num_antennas_; }
  const CombinedFingerprintOptions& options() const { return options_; }

 private:
  FingerprintHistory(const CombinedFingerprintOptions& options, size_t num_antennas,
                     std::unique_ptr<CandidateIndex> index);
  double Score(const Node& query, const NodeKey& candidate, SimilarityMeasure measure);
  void WindowOf(uint32_t robot, const CombinedFingerprint& cf);

  CombinedFingerprintOptions options_;
  size_t num_antennas_;
  std::unique_ptr<CandidateIndex> index_;
  std::vector<std::vector<Node>> robots_;
  std::vector<CombinedFingerprintBuilder> builders_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, uint32_t> ids_;
  // Scratch reused across queries.
  std::vector<NodeKey> candidates_;
  std::vector<const Fingerprint*> window_;
  TermWeights weights_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_FINGERPRINT_HISTORY_H_
