#ifndef TAGFLEET_SLAM_TAGMAP_TAG_PASSES_H_
#define TAGFLEET_SLAM_TAGMAP_TAG_PASSES_H_

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "slam/core/pose2.h"
#include "slam/tagmap/detection_model.h"

namespace tagfleet::slam {

// One inquiry near a tag's place, as change detection sees it.
struct PassInquiry {
  uint32_t robot = 0;
  double stamp_s = 0.0;
  Pose2 pose;
  bool detected = false;  // Any antenna read the tag.
};

// A robot's traversal of a tag's place: its consecutive inquiries near the place.
struct TagPass {
  uint32_t robot = 0;
  double start_s = 0.0;
  double end_s = 0.0;
  size_t inquiries = 0;
  bool detected = false;
  // By the detection model, the probability that the pass reads a tag at the place at least once.
  double detect_probability = 0.0;
};

struct TagPassOptions {
  // A robot's inquiries near the place more than this apart in time belong to different passes:
  // it drove away and came back. 10 s is several metres at the robots' speeds, beyond the
  // spacing of a robot's inquiries on one pass (docs/tag-mapping.md, "Inventory changes").
  double gap_s = 10.0;
  // A pass's inquiries within this distance of each other share the fading of their place, so
  // together they count as one (the tag map's TagMapOptions::correlation_m).
  double correlation_m = 0.5;
};

// Splits the inquiries (any order, any robots) into passes and gives each the probability that it
// would have read a tag at `tag`: 1 - P(every antenna of every inquiry reads 0), each inquiry's
// log P(0) weighted by one over the pass's inquiries within correlation_m of it, and the gain
// class (DetectionModel::SetGainClasses) marginalised once for the whole pass, since a tag keeps
// its class from one inquiry to the next. Passes are sorted by start time.
std::vector<TagPass> SplitIntoPasses(std::span<const PassInquiry> inquiries,
                                     const Eigen::Vector2d& tag, const DetectionModel& model,
                                     const TagPassOptions& options = {});

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_TAG_PASSES_H_
