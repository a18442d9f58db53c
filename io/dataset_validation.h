#ifndef TAGFLEET_IO_DATASET_VALIDATION_H_
#define TAGFLEET_IO_DATASET_VALIDATION_H_

#include <string_view>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/core/odometry.h"

namespace tagfleet::io {

// Robot ids valid, all numbers within the readers' ranges (value_ranges.h), no stamp repeated
// within a robot (order of `poses` does not matter). Messages name `file_name`, the robot and the
// stamp.
[[nodiscard]] Status ValidateStampedPoses(const std::vector<slam::StampedPose>& poses,
                                          std::string_view file_name);

// Everything ReadDataset would reject, checked on data in memory, so that WriteDataset never
// writes a folder that cannot be read back: identifiers, finite values, distinct stamps per robot,
// one fingerprint list per antenna, tag indices within the dictionary, inquiries and ground truth
// only for robots with odometry, inquiries within their robot's odometry time span, distinct
// EPCs in tags.csv, tag changes in time order that fit the tags present (TagChangeChecker).
[[nodiscard]] Status ValidateDataset(const Dataset& dataset);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_DATASET_VALIDATION_H_
