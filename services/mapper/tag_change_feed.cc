#include "services/mapper/tag_change_feed.h"

#include <algorithm>

namespace tagfleet::mapper {

std::vector<transport::TagChangeMsg> UnpublishedChanges(const std::vector<slam::TagChange>& log,
                                                        uint64_t last_published_seq,
                                                        const slam::TagDictionary& tags,
                                                        uint64_t map_version) {
  auto it = std::partition_point(log.begin(), log.end(), [&](const slam::TagChange& c) {
    return c.seq <= last_published_seq;
  });
  std::vector<transport::TagChangeMsg> out;
  out.reserve(static_cast<size_t>(log.end() - it));
  for (; it != log.end(); ++it) {
    if (it->tag >= tags.size()) break;
    transport::TagChangeMsg m;
    m.seq = it->seq;
    m.epc = tags.epc(it->tag);
    m.kind = it->kind;
    m.detected_s = it->detected_s;
    m.change_s = it->change_s;
    if (slam::HasOldPosition(it->kind)) {
      m.old_x_m = it->old_x_m;
      m.old_y_m = it->old_y_m;
    }
    if (slam::HasNewPosition(it->kind)) {
      m.new_x_m = it->new_x_m;
      m.new_y_m = it->new_y_m;
    }
    m.map_version = map_version;
    out.push_back(m);
  }
  return out;
}

}  // namespace tagfleet::mapper
