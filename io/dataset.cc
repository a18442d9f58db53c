#include "io/dataset.h"

#include <algorithm>

#include "io/robot_order.h"

namespace tagfleet::io {
namespace {

slam::Trajectory TrajectoryOf(const std::vector<slam::StampedPose>& poses,
                              const std::string& robot) {
  std::vector<const slam::StampedPose*> mine;
  for (const auto& p : poses) {
    if (p.robot == robot) mine.push_back(&p);
  }
  std::stable_sort(mine.begin(), mine.end(),
                   [](const auto* a, const auto* b) { return a->stamp_s < b->stamp_s; });
  slam::Trajectory trajectory;
  trajectory.stamps_s.reserve(mine.size());
  trajectory.poses.reserve(mine.size());
  for (const auto* p : mine) {
    trajectory.stamps_s.push_back(p->stamp_s);
    trajectory.poses.push_back(p->pose);
  }
  return trajectory;
}

}  // namespace

std::vector<std::string> Dataset::Robots() const { return RobotsInOrder(odometry); }

slam::Trajectory Dataset::OdometryOf(const std::string& robot) const {
  return TrajectoryOf(odometry, robot);
}

slam::Trajectory Dataset::GroundTruthOf(const std::string& robot) const {
  return TrajectoryOf(ground_truth, robot);
}

std::vector<const slam::Inquiry*> Dataset::InquiriesOf(const std::string& robot) const {
  std::vector<const slam::Inquiry*> mine;
  for (const auto& q : inquiries) {
    if (q.robot == robot) mine.push_back(&q);
  }
  std::stable_sort(mine.begin(), mine.end(),
                   [](const auto* a, const auto* b) { return a->stamp_s < b->stamp_s; });
  return mine;
}

}  // namespace tagfleet::io
