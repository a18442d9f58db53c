#include "slam/pipeline/fingerprint_history.h"

#include <algorithm>
#include <cmath>

#include "slam/similarity/seq_similarity.h"
#include "slam/similarity/single_similarity.h"

namespace tagfleet::slam {

StatusOr<FingerprintHistory> FingerprintHistory::Create(const CombinedFingerprintOptions& options,
                                                        size_t num_antennas,
                                                        std::unique_ptr<CandidateIndex> index) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (num_antennas == 0) return InvalidArgumentError("a fingerprint needs at least one antenna");
  if (!index) index = std::make_unique<InvertedCandidateIndex>();
  return FingerprintHistory(options, num_antennas, std::move(index));
}

FingerprintHistory::FingerprintHistory(const CombinedFingerprintOptions& options,
                                       size_t num_antennas, std::unique_ptr<CandidateIndex> index)
    : options_(options), num_antennas_(num_antennas), index_(std::move(index)) {}

uint32_t FingerprintHistory::RobotId(const std::string& robot) {
  auto it = ids_.find(robot);
  if (it != ids_.end()) return it->second;
  const uint32_t id = static_cast<uint32_t>(robots_.size());
  robots_.emplace_back();
  builders_.push_back(std::move(CombinedFingerprintBuilder::Create(options_)).value());
  names_.push_back(robot);
  ids_.emplace(robot, id);
  return id;
}

std::optional<uint32_t> FingerprintHistory::FindRobot(const std::string& robot) const {
  auto it = ids_.find(robot);
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

StatusOr<NodeKey> FingerprintHistory::Add(uint32_t robot, const Inquiry& inquiry,
                                          const Pose2& odom) {
  if (inquiry.fingerprint.num_antennas() != num_antennas_)
    return InvalidArgumentError("inquiry of " + inquiry.robot +
                                " at t=" + std::to_string(inquiry.stamp_s) + " has " +
                                std::to_string(inquiry.fingerprint.num_antennas()) +
                                " antennas, expected " + std::to_string(num_antennas_));
  std::vector<Node>& nodes = robots_[robot];
  const uint32_t index = static_cast<uint32_t>(nodes.size());
  TAGFLEET_ASSIGN_OR_RETURN(auto step, builders_[robot].Add(index, inquiry, odom));
  Node node;
  node.stamp_s = inquiry.stamp_s;
  node.odom = odom;
  if (!nodes.empty()) {
    const Node& prev = nodes.back();
    node.path_m = prev.path_m + std::hypot(odom.x_m - prev.odom.x_m, odom.y_m - prev.odom.y_m);
  }
  node.moving = step.moving();
  node.fingerprint = inquiry.fingerprint;
  node.squared_norms = AntennaSquaredNorms(node.fingerprint);
  node.combined = std::move(step.combined);
  nodes.push_back(std::move(node));
  return NodeKey{robot, index};
}

void FingerprintHistory::MakeCandidate(const NodeKey& key) {
  const Node& n = node(key);
  if (n.combined) index_->Insert(key, *n.combined);
}

void FingerprintHistory::DropReads(const NodeKey& key) {
  Node& n = robots_[key.robot][key.index];
  Fingerprint().antennas.swap(n.fingerprint.antennas);
  std::vector<double>().swap(n.squared_norms);
  n.combined.reset();
}

void FingerprintHistory::WindowOf(uint32_t robot, const CombinedFingerprint& cf) {
  window_.clear();
  const std::vector<Node>& nodes = robots_[robot];
  for (uint64_t s = cf.oldest_seq; s <= cf.newest_seq && s < nodes.size(); ++s) {
    if (nodes[s].moving) window_.push_back(&nodes[s].fingerprint);
  }
}

Status FingerprintHistory::SetMirror(AntennaMirror mirror) {
  if (!mirror.empty() && mirror.size() != num_antennas_)
    return InvalidArgumentError("the antenna mirror covers " + std::to_string(mirror.size()) +
                                " antennas, the fingerprints have " +
                                std::to_string(num_antennas_));
  for (const auto& nodes : robots_)
    if (!nodes.empty())
      return FailedPreconditionError("the antenna mirror must be set before the first inquiry");
  mirror_ = std::move(mirror);
  return Status::Ok();
}

double FingerprintHistory::Score(const QueryView& query, const NodeKey& candidate,
                                 SimilarityMeasure measure) {
  const Node& c = node(candidate);
  switch (measure) {
    case SimilarityMeasure::kSingle:
      return SingleSimilarity(*query.fingerprint, *query.squared_norms, c.fingerprint,
                              c.squared_norms);
    case SimilarityMeasure::kSeq:
      return SeqSimilarity(*query.combined, *c.combined);
    case SimilarityMeasure::kTerm:  // window_ holds the candidate's window (ScoreCandidates).
      return TermSimilarity(*query.weights, window_);
  }
  return 0.0;
}

namespace {
uint64_t Packed(const NodeKey& k) { return (uint64_t{k.robot} << 32) | k.index; }
}  // namespace

int64_t FingerprintHistory::ScoreCandidates(const NodeKey& query_key, SimilarityMeasure measure,
                                            double exclusion_m, const Visit& visit) {
  const Node& query = node(query_key);
  if (!query.combined) return 0;
  candidates_.clear();
  index_->Candidates(*query.combined, candidates_);
  if (measure == SimilarityMeasure::kTerm) weights_.Reset(*query.combined);
  const QueryView same{&query.fingerprint, &query.squared_norms, &*query.combined, &weights_};
  QueryView mirrored;
  if (!mirror_.empty()) {
    mirrored_fingerprint_ = mirror_.Apply(query.fingerprint);
    mirrored_norms_ = mirror_.Apply(query.squared_norms);
    mirrored_combined_ = mirror_.Apply(*query.combined);
    if (measure == SimilarityMeasure::kTerm) mirrored_weights_.Reset(mirrored_combined_);
    mirrored = {&mirrored_fingerprint_, &mirrored_norms_, &mirrored_combined_, &mirrored_weights_};
    // Candidates of the mirrored query that the query itself did not find, in insertion order
    // after the others.
    mirrored_candidates_.clear();
    index_->Candidates(mirrored_combined_, mirrored_candidates_);
    seen_.clear();
    for (const NodeKey& k : candidates_) seen_.push_back(Packed(k));
    std::sort(seen_.begin(), seen_.end());
    for (const NodeKey& k : mirrored_candidates_)
      if (!std::binary_search(seen_.begin(), seen_.end(), Packed(k))) candidates_.push_back(k);
  }
  int64_t scored = 0;
  for (const NodeKey& cand : candidates_) {
    if (cand == query_key) continue;
    if (cand.robot == query_key.robot && std::abs(query.path_m - node(cand).path_m) < exclusion_m)
      continue;
    ++scored;
    // Both hypotheses score the same candidate inquiries: build its window once.
    if (measure == SimilarityMeasure::kTerm) WindowOf(cand.robot, *node(cand).combined);
    const double s = Score(same, cand, measure);
    const double m = mirror_.empty() ? 0.0 : Score(mirrored, cand, measure);
    visit(cand, s, m);
  }
  return scored;
}

std::optional<FingerprintHistory::Match> FingerprintHistory::BestMatch(const NodeKey& query,
                                                                       SimilarityMeasure measure,
                                                                       double exclusion_m,
                                                                       int64_t* scored) {
  std::optional<Match> best;
  const int64_t n =
      ScoreCandidates(query, measure, exclusion_m, [&](const NodeKey& k, double s, double m) {
        const bool mirrored = m > s;
        const double v = mirrored ? m : s;
        if (!best || v > best->similarity) best = Match{k, v, mirrored};
      });
  if (scored) *scored += n;
  return best;
}

}  // namespace tagfleet::slam
