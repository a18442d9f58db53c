#include "slam/eval/rigid_alignment.h"

#include <cassert>
#include <cmath>
#include <cstdlib>

namespace tagfleet::slam {

Pose2 AlignRigid2d(std::span<const Eigen::Vector2d> source,
                   std::span<const Eigen::Vector2d> target) {
  if (source.size() != target.size() || source.empty()) {
    assert(false && "AlignRigid2d needs two non-empty point lists of equal size");
    std::abort();
  }
  const double n = static_cast<double>(source.size());
  Eigen::Vector2d mean_source = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_target = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    mean_source += source[i];
    mean_target += target[i];
  }
  mean_source /= n;
  mean_target /= n;
  double cross = 0.0;
  double dot = 0.0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector2d a = source[i] - mean_source;
    const Eigen::Vector2d b = target[i] - mean_target;
    cross += a.x() * b.y() - a.y() * b.x();
    dot += a.dot(b);
  }
  const double theta = (cross == 0.0 && dot == 0.0) ? 0.0 : std::atan2(cross, dot);
  const Pose2 rotation(0.0, 0.0, theta);
  const Eigen::Vector2d t = mean_target - rotation.rotation() * mean_source;
  return Pose2(t.x(), t.y(), theta);
}

}  // namespace tagfleet::slam
