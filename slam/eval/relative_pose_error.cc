#include "slam/eval/relative_pose_error.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace tagfleet::slam {
namespace {

struct Errors {
  std::vector<double> translation_m;
  std::vector<double> rotation_rad;
};

void CollectPairs(const Trajectory& estimate, const Trajectory& ground_truth, double delta_m,
                  Errors* out) {
  if (estimate.empty() || ground_truth.empty()) return;
  const double t0 = ground_truth.stamps_s.front();
  const double t1 = ground_truth.stamps_s.back();
  std::vector<Pose2> est, truth;
  for (size_t k = 0; k < estimate.size(); ++k) {
    const double t = estimate.stamps_s[k];
    if (t < t0 || t > t1) continue;
    est.push_back(estimate.poses[k]);
    truth.push_back(ground_truth.At(t));
  }
  // Ground-truth path length up to each kept node.
  std::vector<double> path(truth.size(), 0.0);
  for (size_t k = 1; k < truth.size(); ++k)
    path[k] =
        path[k - 1] + std::hypot(truth[k].x_m - truth[k - 1].x_m, truth[k].y_m - truth[k - 1].y_m);
  size_t j = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < truth.size() && path[j] - path[i] < delta_m) ++j;
    if (j >= truth.size()) break;
    const Pose2 e = truth[i].Between(truth[j]).Inverse() * est[i].Between(est[j]);
    out->translation_m.push_back(std::hypot(e.x_m, e.y_m));
    out->rotation_rad.push_back(std::abs(std::remainder(e.theta_rad, 2.0 * M_PI)));
  }
}

RelativePoseErrorStats Summarise(Errors errors, double delta_m) {
  RelativePoseErrorStats s;
  s.delta_m = delta_m;
  s.num_pairs = errors.translation_m.size();
  if (s.num_pairs == 0) return s;
  const double n = static_cast<double>(s.num_pairs);
  double st = 0, st2 = 0, sr = 0, sr2 = 0;
  for (size_t k = 0; k < s.num_pairs; ++k) {
    const double t = errors.translation_m[k], r = errors.rotation_rad[k];
    st += t;
    st2 += t * t;
    sr += r;
    sr2 += r * r;
    s.translation_max_m = std::max(s.translation_max_m, t);
    s.rotation_max_rad = std::max(s.rotation_max_rad, r);
  }
  s.translation_mean_m = st / n;
  s.translation_rmse_m = std::sqrt(st2 / n);
  s.rotation_mean_rad = sr / n;
  s.rotation_rmse_rad = std::sqrt(sr2 / n);
  std::vector<double>& t = errors.translation_m;
  const size_t mid = t.size() / 2;
  std::nth_element(t.begin(), t.begin() + mid, t.end());
  s.translation_median_m = t[mid];
  if (t.size() % 2 == 0) {
    s.translation_median_m =
        0.5 * (s.translation_median_m + *std::max_element(t.begin(), t.begin() + mid));
  }
  return s;
}

}  // namespace

RelativePoseErrorStats ComputeRelativePoseError(const Trajectory& estimate,
                                                const Trajectory& ground_truth, double delta_m) {
  const RobotPair pair{&estimate, &ground_truth};
  return ComputeRelativePoseError(std::span<const RobotPair>(&pair, 1), delta_m);
}

RelativePoseErrorStats ComputeRelativePoseError(std::span<const RobotPair> robots, double delta_m) {
  assert(delta_m > 0.0);
  Errors errors;
  for (const RobotPair& r : robots) CollectPairs(*r.estimate, *r.ground_truth, delta_m, &errors);
  return Summarise(std::move(errors), delta_m);
}

}  // namespace tagfleet::slam
