#ifndef TAGFLEET_SERVICES_MAPPER_TESTING_FEED_H_
#define TAGFLEET_SERVICES_MAPPER_TESTING_FEED_H_

#include <span>
#include <string>
#include <vector>

#include "services/mapper/ingest.h"
#include "services/mapper/mapper_core.h"
#include "slam/core/tag_dictionary.h"

// Feeding a MapperCore by hand, as the service's ingest thread does, for the tests and the
// benchmark.
namespace tagfleet::mapper::testing {

// Offers `m` and, if it is the robot's next one, applies what is ready.
inline OfferOutcome OfferAndApply(MapperCore& core, const RobotMessage& m,
                                  const slam::TagDictionary& tags) {
  const OfferOutcome outcome = core.Offer(m);
  if (outcome == OfferOutcome::kReady) {
    const std::string robot = m.robot();
    (void)core.ApplyReady(std::span<const std::string>(&robot, 1), tags);
  }
  return outcome;
}

// Messages [begin, end) of `order` (clamped to its size).
inline void FeedRange(MapperCore& core, const std::vector<const RobotMessage*>& order, size_t begin,
                      size_t end, const slam::TagDictionary& tags) {
  for (size_t i = begin; i < end && i < order.size(); ++i) OfferAndApply(core, *order[i], tags);
}

}  // namespace tagfleet::mapper::testing

#endif  // TAGFLEET_SERVICES_MAPPER_TESTING_FEED_H_
