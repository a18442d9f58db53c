#ifndef TAGFLEET_SLAM_EVAL_RIGID_ALIGNMENT_H_
#define TAGFLEET_SLAM_EVAL_RIGID_ALIGNMENT_H_

#include <Eigen/Core>
#include <span>

#include "slam/core/pose2.h"

namespace tagfleet::slam {

// The rigid motion T (rotation and translation, no scale) minimising
//   sum_i |target_i - T(source_i)|^2
// (Horn 1987; Umeyama 1991 without scale). In 2-D the rotation has the closed form
//   theta = atan2(sum_i a_i x b_i, sum_i a_i . b_i)
// over the centred points a_i = source_i - mean(source), b_i = target_i - mean(target), and the
// translation is mean(target) - R(theta) mean(source).
// Requires source.size() == target.size() > 0. When the rotation is undetermined (one point, or
// all source or target points coincide) theta is 0.
Pose2 AlignRigid2d(std::span<const Eigen::Vector2d> source,
                   std::span<const Eigen::Vector2d> target);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_EVAL_RIGID_ALIGNMENT_H_
