#ifndef TAGFLEET_SLAM_TAGMAP_TAGMAP_TEST_UTIL_H_
#define TAGFLEET_SLAM_TAGMAP_TAGMAP_TEST_UTIL_H_

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "slam/tagmap/detection_model.h"
#include "slam/tagmap/tag_posterior.h"

namespace tagfleet::slam::testing {

// One straight pass along the x axis from 0 to 10 m, an inquiry every 0.25 m, each with the
// count the model expects for `tag` (antenna 0).
inline std::vector<TagObservation> StraightPass(const DetectionModel& model,
                                                const Eigen::Vector2d& tag) {
  std::vector<TagObservation> obs;
  for (double s = 0.0; s <= 10.0; s += 0.25) {
    TagObservation o;
    o.pose = Pose2(s, 0.0, 0.0);
    o.counts = {static_cast<uint32_t>(
        std::lround(8 * model.Rate(0, o.pose.Inverse().TransformPoint(tag))))};
    obs.push_back(o);
  }
  return obs;
}

}  // namespace tagfleet::slam::testing

#endif  // TAGFLEET_SLAM_TAGMAP_TAGMAP_TEST_UTIL_H_
