#include "slam/pipeline/candidate_index.h"

#include <algorithm>

namespace tagfleet::slam {

void InvertedCandidateIndex::Insert(const NodeKey& key, const CombinedFingerprint& combined) {
  const uint32_t id = static_cast<uint32_t>(keys_.size());
  keys_.push_back(key);
  seen_.push_back(0);
  if (postings_.size() < combined.antennas.size()) postings_.resize(combined.antennas.size());
  for (size_t a = 0; a < combined.antennas.size(); ++a) {
    auto& lists = postings_[a];
    for (const TagCount& c : combined.antennas[a].sums) {
      if (lists.size() <= c.tag) lists.resize(static_cast<size_t>(c.tag) + 1);
      lists[c.tag].push_back(id);
    }
  }
}

void InvertedCandidateIndex::Candidates(const CombinedFingerprint& query,
                                        std::vector<NodeKey>& out) {
  if (++generation_ == 0) {  // Wrapped: forget every mark.
    std::fill(seen_.begin(), seen_.end(), 0);
    generation_ = 1;
  }
  hits_.clear();
  const size_t num_antennas = std::min(query.antennas.size(), postings_.size());
  for (size_t a = 0; a < num_antennas; ++a) {
    const auto& lists = postings_[a];
    for (const TagCount& c : query.antennas[a].sums) {
      if (c.tag >= lists.size()) continue;
      for (uint32_t id : lists[c.tag]) {
        if (seen_[id] == generation_) continue;
        seen_[id] = generation_;
        hits_.push_back(id);
      }
    }
  }
  std::sort(hits_.begin(), hits_.end());
  for (uint32_t id : hits_) out.push_back(keys_[id]);
}

}  // namespace tagfleet::slam
