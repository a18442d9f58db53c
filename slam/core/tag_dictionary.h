#ifndef TAGFLEET_SLAM_CORE_TAG_DICTIONARY_H_
#define TAGFLEET_SLAM_CORE_TAG_DICTIONARY_H_

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "slam/core/epc.h"

namespace tagfleet::slam {

// Dense index of a tag, assigned in order of first appearance.
using TagIndex = uint32_t;

// Maps EPCs to dense indices so that fingerprints are sparse vectors over small integers.
class TagDictionary {
 public:
  // Returns the existing index of `epc` or assigns the next one.
  TagIndex Intern(const Epc& epc);
  std::optional<TagIndex> Find(const Epc& epc) const;
  // `index` must be < size().
  const Epc& epc(TagIndex index) const { return epcs_.at(index); }
  size_t size() const { return epcs_.size(); }
  const std::vector<Epc>& epcs() const { return epcs_; }

 private:
  std::vector<Epc> epcs_;
  std::unordered_map<Epc, TagIndex, EpcHash> index_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_CORE_TAG_DICTIONARY_H_
