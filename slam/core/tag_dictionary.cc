#include "slam/core/tag_dictionary.h"

namespace tagfleet::slam {

TagIndex TagDictionary::Intern(const Epc& epc) {
  auto [it, inserted] = index_.try_emplace(epc, static_cast<TagIndex>(epcs_.size()));
  if (inserted) epcs_.push_back(epc);
  return it->second;
}

std::optional<TagIndex> TagDictionary::Find(const Epc& epc) const {
  auto it = index_.find(epc);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace tagfleet::slam
