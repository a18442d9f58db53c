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
#include "slam/similarity/antenna_mirror.h"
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
    // The better score came with the query's antennas mirrored: the robot passed the place the
    // other way round.
    bool mirrored = false;
  };
  // A candidate's scores as-is and with the query's antennas mirrored (0 without a mirror).
  using Visit = std::function<void(const NodeKey&, double same, double mirrored)>;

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

  // Opposite-direction matching: every candidate is also scored against the query with its
  // antennas mirrored. Before the first Add; the mirror must cover num_antennas().
  [[nodiscard]] Status SetMirror(AntennaMirror mirror);
  const AntennaMirror& mirror() const { return mirror_; }

  // Calls `visit(candidate, same, mirrored)` for every candidate of `query` (which must have a
  // combined fingerprint) sharing a tag with it (or, with a mirror, with the mirrored query),
  // except the same robot's nodes less than `exclusion_m` back along its path. Returns the
  // number of candidates scored.
  int64_t ScoreCandidates(const NodeKey& query, SimilarityMeasure measure, double exclusion_m,
                          const Visit& visit);
  // The best candidate and hypothesis (first inserted wins ties, as-is wins a tie with
  // mirrored), or nullopt if there is none.
  std::optional<Match> BestMatch(const NodeKey& query, SimilarityMeasure measure,
                                 double exclusion_m, int64_t* scored = nullptr);

  // Frees the inquiry's reads and combined fingerprint, keeping its stamp and odometry: for an
  // inquiry that is no candidate and lies behind every window still to be formed (place
  // reduction). Scoring it as a query or candidate afterwards is a programmer error.
  void DropReads(const NodeKey& key);
  const Node& node(const NodeKey& key) const { return robots_[key.robot][key.index]; }
  const std::vector<Node>& nodes(uint32_t robot) const { return robots_[robot]; }
  size_t num_antennas() const { return num_antennas_; }
  const CombinedFingerprintOptions& options() const { return options_; }
  // Combined fingerprints that later queries are scored against.
  size_t candidate_documents() const { return index_->size(); }

 private:
  FingerprintHistory(const CombinedFingerprintOptions& options, size_t num_antennas,
                     std::unique_ptr<CandidateIndex> index);
  // The query's side of a comparison, as-is or mirrored.
  struct QueryView {
    const Fingerprint* fingerprint = nullptr;
    const std::vector<double>* squared_norms = nullptr;
    const CombinedFingerprint* combined = nullptr;
    const TermWeights* weights = nullptr;
  };
  // For S_term, window_ must hold the candidate's window (WindowOf).
  double Score(const QueryView& query, const NodeKey& candidate, SimilarityMeasure measure);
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
  AntennaMirror mirror_;
  Fingerprint mirrored_fingerprint_;
  std::vector<double> mirrored_norms_;
  CombinedFingerprint mirrored_combined_;
  TermWeights mirrored_weights_;
  std::vector<NodeKey> mirrored_candidates_;
  std::vector<uint64_t> seen_;  // Packed keys of this query's candidates, sorted.
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_FINGERPRINT_HISTORY_H_
