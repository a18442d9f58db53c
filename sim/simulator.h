#ifndef TAGFLEET_SIM_SIMULATOR_H_
#define TAGFLEET_SIM_SIMULATOR_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "sim/inventory_change_options.h"
#include "sim/rfid_sensor_model.h"
#include "sim/scenarios.h"
#include "slam/core/pose2.h"

namespace tagfleet::sim {

struct SimulationOptions {
  std::string scenario;  // a name of ScenarioNames()
  uint64_t seed = 1;
  std::optional<int> robots;         // default: the scenario's
  std::optional<double> length_m;    // driving length per robot; default: drawn per robot
  bool noise_free_odometry = false;  // odometry = ground truth in the odom frame
  // Loop routes: probability that a loop is driven in the robot's dominant sense of rotation
  // (so that an aisle is passed in its usual direction); default: the scenario's.
  std::optional<double> same_direction_probability;
  // Tags that move, disappear and appear during the run; none by default. Drawn from their own
  // stream ("inventory") over a horizon that does not depend on the robots.
  InventoryChangeOptions inventory_changes;
};

struct RobotSummary {
  std::string robot;
  slam::Pose2 start_pose;  // map frame
  double length_m = 0.0;
  double duration_s = 0.0;
  double moving_time_s = 0.0;
  size_t inquiries = 0;
};

struct SimulationSummary {
  std::string scenario;
  uint64_t seed = 0;
  size_t tags = 0;
  double floor_area_m2 = 0.0;
  std::vector<RobotSummary> robots;
  size_t inquiries = 0;
  // Per antenna pair (left, right): mean number of distinct tags an inquiry detected.
  std::vector<double> mean_tags_per_inquiry;
  // Mean count over the (inquiry, antenna pair, tag) entries with count > 0.
  double mean_count_per_detection = 0.0;
  // count_histogram[c]: number of such entries with count c (index 0 unused).
  std::vector<uint64_t> count_histogram;
  size_t tags_ever_detected = 0;
  ReadStats reads;
  // Inventory changes generated (dataset.tag_changes), over the first change_horizon_h hours;
  // changes_enabled iff any rate was set.
  bool changes_enabled = false;
  int change_horizon_h = 0;
  size_t tags_moved = 0;
  size_t tags_removed = 0;
  size_t tags_added = 0;
};

struct SimulationResult {
  io::Dataset dataset;
  SimulationSummary summary;
};

// Rejects bad option values with a message that names the option.
[[nodiscard]] Status ValidateOptions(const SimulationOptions& options);

// Simulates options.scenario. Deterministic in options: one master seed, with independent
// streams per component and per robot, so robot r_k's data do not depend on how many robots run.
[[nodiscard]] StatusOr<SimulationResult> Simulate(const SimulationOptions& options);
// The same with an explicit configuration (options.scenario is ignored), for experiments.
[[nodiscard]] StatusOr<SimulationResult> SimulateScenario(const ScenarioConfig& config,
                                                          const SimulationOptions& options);

// A few human-readable lines: robots, lengths, inquiries, tags, tags per inquiry per antenna, and
// the inventory changes when there are any.
std::string FormatSummary(const SimulationSummary& summary);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_SIMULATOR_H_
