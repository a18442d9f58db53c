#ifndef TAGFLEET_SIM_ROUTE_H_
#define TAGFLEET_SIM_ROUTE_H_

#include <Eigen/Core>
#include <vector>

#include "sim/smooth_path.h"

namespace tagfleet::sim {

// The robot waits here for duration_s (keeps inquiring) before driving on.
struct Stop {
  double s_m = 0.0;
  double duration_s = 0.0;
};

// A stretch driven forwards without reversing. Between runs the robot turns on the spot.
struct DriveRun {
  SmoothPath path;
  double length_m = 0.0;    // driven part of the path, <= path.length_m()
  std::vector<Stop> stops;  // ascending s_m, within [0, length_m]
};

struct Route {
  std::vector<DriveRun> runs;
  double DriveLengthM() const;
};

// A waypoint of a planned route, with an optional stop there.
struct RoutePoint {
  Eigen::Vector2d xy_m;
  double stop_s = 0.0;
};

// Turns waypoints into runs: splits where the route turns back on itself (the robot turns on the
// spot there), rounds the other corners with fillets, and cuts the route after max_length_m of
// driving.
Route BuildRoute(const std::vector<RoutePoint>& points, double fillet_radius_m,
                 double max_length_m);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_ROUTE_H_
