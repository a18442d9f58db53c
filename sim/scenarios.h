#ifndef TAGFLEET_SIM_SCENARIOS_H_
#define TAGFLEET_SIM_SCENARIOS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "sim/layout.h"
#include "sim/odometry_noise.h"
#include "sim/path_planner.h"
#include "sim/rfid_sensor_model.h"
#include "sim/tag_placement.h"
#include "sim/trajectory_generator.h"

namespace tagfleet::sim {

enum class RouteKind { kLoops, kCorridor };

// Everything that defines one simulated environment and how robots move and sense in it.
// docs/simulator.md explains each value.
struct ScenarioConfig {
  std::string name;
  uint8_t epc_code = 0;  // scenario byte of the tags' EPCs
  Layout layout;
  TagPlacementSpec tags;
  RfidSensorParams rfid;
  MotionSpec motion;
  OdometryNoiseParams odometry;

  RouteKind route_kind = RouteKind::kLoops;
  LoopRouteSpec loops;         // length_m is set per robot
  CorridorRouteSpec corridor;  // length_m is set per robot
  // Per-robot driving length when --length is not given: uniform in [min, max].
  double default_length_min_m = 100.0;
  double default_length_max_m = 100.0;
  int default_robots = 1;
  // Robots start at the layout's docks in order (true) or at random grid nodes (false).
  bool start_at_docks = false;

  // Time between inquiries: period plus uniform jitter in [-jitter, +jitter].
  double inquiry_period_s = 0.72;
  double inquiry_jitter_s = 0.05;
};

// Names accepted by ScenarioByName, sorted.
std::vector<std::string> ScenarioNames();
StatusOr<ScenarioConfig> ScenarioByName(std::string_view name);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_SCENARIOS_H_
