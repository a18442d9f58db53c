#include "sim/scenarios.h"

#include <algorithm>

namespace tagfleet::sim {
namespace {

// Shared by every scenario: the robot, its reader and its odometry. Values and their sources are
// in docs/simulator.md.
ScenarioConfig Common() {
  ScenarioConfig c;
  c.rfid = RfidSensorParams::TwoPairsAt45Degrees();
  c.odometry.wheelbase_m = 0.45;
  c.odometry.wheel_radius_error_stddev = 0.0022;
  c.odometry.wheelbase_error_stddev = 0.015;
  c.odometry.wheel_slip_stddev_sqrt_m = 0.006;
  c.motion.min_speed_mps = 0.3;
  c.motion.max_speed_mps = 0.45;
  return c;
}

// Paper Sect. V-A, first environment: about 195 m^2, several loops and short corridors, more
// than 400 tags at different heights and orientations; ten loop trajectories of 68-295 m with
// 313-1213 inquiries in 4-14 minutes.
ScenarioConfig Supermarket(const std::string& name, uint8_t code, int tag_count) {
  ScenarioConfig c = Common();
  c.name = name;
  c.epc_code = code;
  GridLayoutSpec g;
  g.name = name;
  g.block_cols = 3;
  g.block_rows = 2;
  g.block_size_x_m = 3.1;
  g.block_size_y_m = 3.1;
  g.aisle_width_x_m = 1.6;
  g.aisle_width_y_m = 1.6;
  g.wall_storage_depth_x_m = 0.4;
  g.wall_storage_depth_y_m = 0.4;
  g.block_kind = "shelf";
  g.block_attenuation_db = 10.0;
  g.wall_storage_attenuation_db = 10.0;
  g.tags_on_block_ends = true;
  c.layout = BuildGridLayout(g);  // 16.5 m x 11.8 m = 194.7 m^2
  c.tags.count = tag_count;
  c.tags.z_min_m = 0.1;
  c.tags.z_max_m = 1.8;
  c.route_kind = RouteKind::kLoops;
  c.loops.fillet_radius_m = 0.6;
  c.loops.proximity_decay_m = 10.0;
  c.loops.stops = {0.05, 3.0, 12.0};
  c.default_length_min_m = 68.0;
  c.default_length_max_m = 295.0;
  c.default_robots = 1;
  c.start_at_docks = false;
  // 313-1213 inquiries in 4-14 min: 1.30-1.44 per second.
  c.inquiry_period_s = 0.72;
  c.inquiry_jitter_s = 0.05;
  return c;
}

// Paper Sect. V-A, training set: corridor 28 m x 3 m with 240 tags, steered by hand on arbitrary
// paths, 727 m in 41 minutes with 10613 inquiries.
ScenarioConfig Corridor() {
  ScenarioConfig c = Common();
  c.name = "corridor";
  c.epc_code = 0x03;
  c.layout = BuildCorridorLayout("corridor", 28.0, 3.0, 15.0);
  c.tags.count = 240;
  c.tags.z_min_m = 0.2;
  c.tags.z_max_m = 2.0;
  c.route_kind = RouteKind::kCorridor;
  c.corridor.x_min_m = 1.0;
  c.corridor.x_max_m = 27.0;
  c.corridor.y_m = 1.5;
  c.corridor.min_leg_m = 4.0;
  c.corridor.stops = {0.1, 3.0, 15.0};
  // A person steering across a 3 m corridor: up to 0.6 m either side of the centre, which keeps
  // the 0.26 m body radius 0.6 m off the walls.
  c.motion.wander.amplitude_m = 0.6;
  c.motion.wander.min_wavelength_m = 5.0;
  c.motion.wander.max_wavelength_m = 20.0;
  c.default_length_min_m = 727.0;
  c.default_length_max_m = 727.0;
  c.default_robots = 1;
  // 10613 inquiries in 41 min.
  c.inquiry_period_s = 41.0 * 60.0 / 10613.0;
  c.inquiry_jitter_s = 0.02;
  return c;
}

// Not in the paper: a pallet warehouse for fleets. Long aisles between rack rows, cross-aisles at
// both ends and in the middle, thousands of tags on pallets at three rack levels.
ScenarioConfig Warehouse() {
  ScenarioConfig c = Common();
  c.name = "warehouse";
  c.epc_code = 0x04;
  GridLayoutSpec g;
  g.name = "warehouse";
  g.block_cols = 2;
  g.block_rows = 7;
  g.block_size_x_m = 20.0;
  g.block_size_y_m = 1.2;
  g.aisle_width_x_m = 3.0;
  g.aisle_width_y_m = 2.6;
  g.wall_storage_depth_x_m = 0.0;
  g.wall_storage_depth_y_m = 1.0;
  g.block_kind = "rack";
  g.block_attenuation_db = 12.0;
  g.wall_storage_attenuation_db = 12.0;
  g.tags_on_block_ends = false;
  c.layout = BuildGridLayout(g);  // 49 m x 31.2 m, 8 aisles of 40 m
  c.tags.count = 3000;
  c.tags.z_levels_m = {0.3, 1.6, 2.9};
  c.tags.z_level_jitter_m = 0.2;
  c.route_kind = RouteKind::kLoops;
  c.loops.fillet_radius_m = 1.0;
  c.loops.proximity_decay_m = 25.0;
  c.loops.stops = {0.03, 3.0, 12.0};
  c.motion.wander.amplitude_m = 0.2;
  c.default_length_min_m = 250.0;
  c.default_length_max_m = 400.0;
  c.default_robots = 3;
  c.start_at_docks = true;
  c.inquiry_period_s = 0.72;
  c.inquiry_jitter_s = 0.05;
  return c;
}

// The warehouse with every loop driven in either sense with equal probability, so that a revisit
// of an aisle is in the opposite direction half of the time (2 p (1 - p) = 0.5), as when robots
// take whichever way is shorter. The share is fixed by the scenario, not tuned.
ScenarioConfig WarehouseBothWays() {
  ScenarioConfig c = Warehouse();
  c.name = "warehouse-both-ways";
  c.epc_code = 0x05;
  c.loops.same_direction_probability = 0.5;
  return c;
}

}  // namespace

std::vector<std::string> ScenarioNames() {
  return {"corridor", "sparse", "supermarket", "warehouse", "warehouse-both-ways"};
}

StatusOr<ScenarioConfig> ScenarioByName(std::string_view name) {
  if (name == "supermarket") return Supermarket("supermarket", 0x01, 420);
  // Paper Sect. V-A, second environment: similar in size and shape, fewer tags (the paper gives
  // no number; 120 is our choice).
  if (name == "sparse") return Supermarket("sparse", 0x02, 120);
  if (name == "corridor") return Corridor();
  if (name == "warehouse") return Warehouse();
  if (name == "warehouse-both-ways") return WarehouseBothWays();
  std::string known;
  for (const auto& n : ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
  return InvalidArgumentError("unknown scenario '" + std::string(name) + "' (known: " + known +
                              ")");
}

}  // namespace tagfleet::sim
