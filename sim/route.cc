#include "sim/route.h"

#include <cmath>

namespace tagfleet::sim {
namespace {

// The route turns back at b if a -> b and b -> c point in nearly opposite directions.
bool Reverses(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = (b - a).normalized(), v = (c - b).normalized();
  return u.dot(v) < -0.996;  // more than ~175 degrees
}

DriveRun MakeRun(const std::vector<RoutePoint>& pts, double fillet_radius_m) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(pts.size());
  for (const auto& p : pts) xy.push_back(p.xy_m);
  DriveRun run;
  run.path = SmoothPath::FromPolyline(xy, fillet_radius_m);
  run.length_m = run.path.length_m();
  const auto& point_s = run.path.point_s_m();
  for (size_t i = 0; i < pts.size() && i < point_s.size(); ++i) {
    if (pts[i].stop_s > 0.0) run.stops.push_back({point_s[i], pts[i].stop_s});
  }
  return run;
}

}  // namespace

double Route::DriveLengthM() const {
  double sum = 0.0;
  for (const auto& r : runs) sum += r.length_m;
  return sum;
}

Route BuildRoute(const std::vector<RoutePoint>& input, double fillet_radius_m,
                 double max_length_m) {
  // Merge consecutive duplicates, keeping the longer stop.
  std::vector<RoutePoint> pts;
  for (const auto& p : input) {
    if (!pts.empty() && (p.xy_m - pts.back().xy_m).norm() < 1e-9) {
      pts.back().stop_s = std::max(pts.back().stop_s, p.stop_s);
    } else {
      pts.push_back(p);
    }
  }
  Route route;
  if (pts.size() < 2) return route;
  std::vector<RoutePoint> current = {pts[0]};
  for (size_t i = 1; i < pts.size(); ++i) {
    current.push_back(pts[i]);
    if (i + 1 < pts.size() && Reverses(pts[i - 1].xy_m, pts[i].xy_m, pts[i + 1].xy_m)) {
      route.runs.push_back(MakeRun(current, fillet_radius_m));
      current = {pts[i]};
      current.back().stop_s = 0.0;  // the stop belongs to the end of the previous run
    }
  }
  if (current.size() >= 2) route.runs.push_back(MakeRun(current, fillet_radius_m));

  double driven = 0.0;
  for (size_t r = 0; r < route.runs.size(); ++r) {
    DriveRun& run = route.runs[r];
    if (driven + run.length_m >= max_length_m) {
      run.length_m = max_length_m - driven;
      std::erase_if(run.stops, [&](const Stop& s) { return s.s_m > run.length_m; });
      route.runs.resize(r + 1);
      break;
    }
    driven += run.length_m;
  }
  return route;
}

}  // namespace tagfleet::sim
