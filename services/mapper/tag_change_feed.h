#ifndef TAGFLEET_SERVICES_MAPPER_TAG_CHANGE_FEED_H_
#define TAGFLEET_SERVICES_MAPPER_TAG_CHANGE_FEED_H_

#include <cstdint>
#include <vector>

#include "slam/core/tag_change.h"
#include "slam/core/tag_dictionary.h"
#include "transport/messages.h"

namespace tagfleet::mapper {

// The changes of the tag map's change log (slam::TagMap::changes(), in seq order) that come
// after `last_published_seq`, as messages of tagfleet/tag_change: EPCs from `tags`, positions the
// kind does not carry as 0, and `map_version` (the round's graph version). Stops before the
// first change whose tag `tags` does not hold yet, so that it goes out in a later round rather
// than never.
std::vector<transport::TagChangeMsg> UnpublishedChanges(const std::vector<slam::TagChange>& log,
                                                        uint64_t last_published_seq,
                                                        const slam::TagDictionary& tags,
                                                        uint64_t map_version);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_TAG_CHANGE_FEED_H_
