#ifndef TAGFLEET_SLAM_TAGMAP_SITE_PLAN_H_
#define TAGFLEET_SLAM_TAGMAP_SITE_PLAN_H_

#include <Eigen/Core>
#include <vector>

namespace tagfleet::slam {

// An axis-aligned area of the site where tagged goods are kept (a shelf block, a rack bay), in the
// map frame. Corners in any order.
struct PlanArea {
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
};

// The site's storage plan: where tags can be. A tag posterior with a plan (TagPosteriorOptions::
// site_plan) prefers cells on or next to an area, which removes the posterior's spread into the
// aisles and across them that the reads alone cannot rule out. The plan must be in the frame of
// the trajectories the tags are mapped along (robots started from known poses, or a map
// registered to the plan).
class SitePlan {
 public:
  SitePlan() = default;
  explicit SitePlan(std::vector<PlanArea> areas);

  bool empty() const { return areas_.empty(); }
  size_t size() const { return areas_.size(); }

  // Distance from p to the nearest area, 0 inside one. Beyond `cap_m` of every area it returns
  // cap_m (callers need no more: the prior is flat there).
  double DistanceM(const Eigen::Vector2d& p, double cap_m) const;

 private:
  std::vector<PlanArea> areas_;
  // A uniform grid of buckets over the plan's bounding box grown by the largest cap the buckets
  // answer; each lists the areas within that cap of any of its points.
  double x0_ = 0.0, y0_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> buckets_;
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_SITE_PLAN_H_
