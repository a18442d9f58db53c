#include "slam/tagmap/site_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagfleet::slam {

namespace {

// The buckets answer queries whose cap is at most this; larger caps scan every area.
constexpr double kBucketReachM = 4.0;
constexpr double kBucketM = 1.0;

double DistanceToArea(const PlanArea& a, const Eigen::Vector2d& p) {
  const double dx = std::max({a.x0_m - p.x(), 0.0, p.x() - a.x1_m});
  const double dy = std::max({a.y0_m - p.y(), 0.0, p.y() - a.y1_m});
  return std::hypot(dx, dy);
}

}  // namespace

SitePlan::SitePlan(std::vector<PlanArea> areas) : areas_(std::move(areas)) {
  if (areas_.empty()) return;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (PlanArea& a : areas_) {
    if (a.x0_m > a.x1_m) std::swap(a.x0_m, a.x1_m);
    if (a.y0_m > a.y1_m) std::swap(a.y0_m, a.y1_m);
    x0 = std::min(x0, a.x0_m);
    y0 = std::min(y0, a.y0_m);
    x1 = std::max(x1, a.x1_m);
    y1 = std::max(y1, a.y1_m);
  }
  x0_ = x0 - kBucketReachM;
  y0_ = y0 - kBucketReachM;
  nx_ = static_cast<int>(std::ceil((x1 + kBucketReachM - x0_) / kBucketM)) + 1;
  ny_ = static_cast<int>(std::ceil((y1 + kBucketReachM - y0_) / kBucketM)) + 1;
  buckets_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (int k = 0; k < static_cast<int>(areas_.size()); ++k) {
    const PlanArea& a = areas_[k];
    // Every bucket with a point within reach of the area lists it.
    const int i0 =
        std::max(0, static_cast<int>(std::floor((a.x0_m - kBucketReachM - x0_) / kBucketM)));
    const int i1 =
        std::min(nx_ - 1, static_cast<int>(std::floor((a.x1_m + kBucketReachM - x0_) / kBucketM)));
    const int j0 =
        std::max(0, static_cast<int>(std::floor((a.y0_m - kBucketReachM - y0_) / kBucketM)));
    const int j1 =
        std::min(ny_ - 1, static_cast<int>(std::floor((a.y1_m + kBucketReachM - y0_) / kBucketM)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) buckets_[static_cast<size_t>(j) * nx_ + i].push_back(k);
  }
}

double SitePlan::DistanceM(const Eigen::Vector2d& p, double cap_m) const {
  double best = cap_m;
  const int i = static_cast<int>(std::floor((p.x() - x0_) / kBucketM));
  const int j = static_cast<int>(std::floor((p.y() - y0_) / kBucketM));
  if (cap_m <= kBucketReachM && i >= 0 && j >= 0 && i < nx_ && j < ny_) {
    // p's bucket lists every area within reach of any of its points, so every area within
    // cap_m of p.
    for (int k : buckets_[static_cast<size_t>(j) * nx_ + i])
      best = std::min(best, DistanceToArea(areas_[k], p));
    return best;
  }
  // The grid spans the plan's box plus reach: off it, every area is farther than cap_m.
  if (cap_m <= kBucketReachM && !areas_.empty()) return best;
  for (const PlanArea& a : areas_) best = std::min(best, DistanceToArea(a, p));
  return best;
}

}  // namespace tagfleet::slam
