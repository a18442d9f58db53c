#ifndef TAGFLEET_SIM_PATH_PLANNER_H_
#define TAGFLEET_SIM_PATH_PLANNER_H_

#include <vector>

#include "sim/layout.h"
#include "sim/random_streams.h"
#include "sim/route.h"

namespace tagfleet::sim {

struct StopSpec {
  double probability = 0.05;  // per waypoint passed
  double min_s = 3.0;
  double max_s = 12.0;
};

// Laps around the loops of a grid layout. The paper's method recognises places revisited in a
// similar heading, so the robot keeps mostly one sense of rotation and repeats loops.
struct LoopRouteSpec {
  double length_m = 100.0;
  double same_direction_probability = 0.8;
  // Laps per chosen loop: 1, plus one more with this probability, up to max_laps.
  double extra_lap_probability = 0.5;
  int max_laps = 3;
  // Loops are chosen with weight exp(-distance to reach them / decay).
  double proximity_decay_m = 10.0;
  double fillet_radius_m = 0.6;
  StopSpec stops;
};

// Waypoints (grid nodes) of a loop route that starts at start_node and is at least
// spec.length_m + extra_m long (the caller cuts it to length after smoothing).
std::vector<RoutePoint> PlanLoopPoints(const WaypointGraph& graph, int start_node,
                                       const LoopRouteSpec& spec, double extra_m, Rng& rng);
Route PlanLoopRoute(const WaypointGraph& graph, int start_node, const LoopRouteSpec& spec,
                    Rng& rng);

// Back and forth along a corridor centre line, turning at random places, as a person steering
// the robot by hand for training data would.
struct CorridorRouteSpec {
  double length_m = 727.0;
  double x_min_m = 1.0;
  double x_max_m = 27.0;
  double y_m = 1.5;
  double min_leg_m = 4.0;
  StopSpec stops;
};

Route PlanCorridorRoute(const CorridorRouteSpec& spec, Rng& rng);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_PATH_PLANNER_H_
