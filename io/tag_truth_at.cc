#include "io/tag_truth_at.h"

#include "io/number_format.h"

namespace tagfleet::io {

TagChangeChecker::TagChangeChecker(const std::vector<TagTruth>& initial) {
  for (const TagTruth& t : initial) tags_.try_emplace(t.epc);
}

std::optional<TagChangeChecker::Problem> TagChangeChecker::Apply(const TagChangeTruth& change) {
  if (last_stamp_s_.has_value() && change.stamp_s < *last_stamp_s_) {
    return Problem{"stamp_s", FormatDouble(change.stamp_s) + " is before the previous change at " +
                                  FormatDouble(*last_stamp_s_) + "; changes must be in time order"};
  }
  const std::string epc = "EPC " + change.epc.ToString();
  const std::string kind = slam::TagChangeKindName(change.kind);
  const auto it = tags_.find(change.epc);
  if (change.kind == slam::TagChangeKind::kAppeared) {
    if (it != tags_.end() && it->second.present) {
      return Problem{"epc",
                     epc + " appeared while it is present (" +
                         (it->second.in_tags_file ? std::string("listed in ") + kTagsFile
                                                  : "since " + FormatDouble(it->second.since_s)) +
                         ")"};
    }
    tags_[change.epc] = State{true, change.stamp_s, false};
  } else {
    if (it == tags_.end()) {
      return Problem{"epc", epc + " " + kind + " before it exists (not in " +
                                std::string(kTagsFile) + " and not appeared before)"};
    }
    if (!it->second.present) {
      return Problem{"epc", epc + " " + kind + " after it went missing at " +
                                FormatDouble(it->second.since_s)};
    }
    it->second.since_s = change.stamp_s;
    it->second.in_tags_file = false;
    if (change.kind == slam::TagChangeKind::kMissing) it->second.present = false;
  }
  last_stamp_s_ = change.stamp_s;
  return std::nullopt;
}

std::vector<TagTruth> TagTruthAt(const Dataset& dataset, double t_s) {
  std::vector<TagTruth> tags = dataset.tag_truth;
  std::vector<bool> present(tags.size(), true);
  std::unordered_map<slam::Epc, size_t, slam::EpcHash> slot;
  for (size_t i = 0; i < tags.size(); ++i) slot.emplace(tags[i].epc, i);
  for (const TagChangeTruth& c : dataset.tag_changes) {
    if (c.stamp_s > t_s) break;  // In time order.
    auto [it, added] = slot.try_emplace(c.epc, tags.size());
    if (added) {
      tags.push_back({c.epc, c.x_m, c.y_m});
      present.push_back(true);
      continue;
    }
    tags[it->second].x_m = c.x_m;
    tags[it->second].y_m = c.y_m;
    present[it->second] = c.kind != slam::TagChangeKind::kMissing;
  }
  std::vector<TagTruth> out;
  out.reserve(tags.size());
  for (size_t i = 0; i < tags.size(); ++i) {
    if (present[i]) out.push_back(tags[i]);
  }
  return out;
}

}  // namespace tagfleet::io
