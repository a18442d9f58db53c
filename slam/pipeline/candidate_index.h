#ifndef TAGFLEET_SLAM_PIPELINE_CANDIDATE_INDEX_H_
#define TAGFLEET_SLAM_PIPELINE_CANDIDATE_INDEX_H_

#include <cstdint>
#include <vector>

#include "slam/graph/node_key.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::slam {

// Candidate generation for loop-closure detection. A candidate must share at least one tag with
// the query on some antenna: under all three measures a window that shares no tag scores 0
// (S_single and S_seq are products of cosines, and S_term's candidate score under the query's
// weights is 0), so nothing above a threshold > 0 is lost by skipping the others.
class CandidateIndex {
 public:
  virtual ~CandidateIndex() = default;
  virtual void Insert(const NodeKey& key, const CombinedFingerprint& combined) = 0;
  // Appends each inserted key sharing a tag with `query` on some antenna, once, in insertion
  // order.
  virtual void Candidates(const CombinedFingerprint& query, std::vector<NodeKey>& out) = 0;
  virtual size_t size() const = 0;
};

// Postings per (antenna, tag) over the window sums, in memory.
class InvertedCandidateIndex : public CandidateIndex {
 public:
  void Insert(const NodeKey& key, const CombinedFingerprint& combined) override;
  void Candidates(const CombinedFingerprint& query, std::vector<NodeKey>& out) override;
  size_t size() const override { return keys_.size(); }

 private:
  std::vector<NodeKey> keys_;  // Entry id -> key.
  // postings_[antenna][tag] = entry ids, increasing.
  std::vector<std::vector<std::vector<uint32_t>>> postings_;
  std::vector<uint32_t> seen_;  // Per entry: the query generation that last visited it.
  uint32_t generation_ = 0;
  std::vector<uint32_t> hits_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_PIPELINE_CANDIDATE_INDEX_H_
