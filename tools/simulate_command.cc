// `tagfleet simulate`: writes a simulated dataset folder.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "io/dataset.h"
#include "sim/scenarios.h"
#include "sim/simulator.h"
#include "slam/core/tag_change.h"
#include "tools/command_registry.h"
#include "tools/inventory_change_flags.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct SimulateOptions {
  std::string scenario;
  uint64_t seed = 1;
  std::string out;
  int robots = 0;         // 0: the scenario's default
  double length_m = 0.0;  // 0: drawn per robot
  bool noise_free_odometry = false;
  double same_direction_probability = -1.0;  // < 0: the scenario's
  sim::InventoryChangeOptions inventory_changes;
  bool json = false;
};

nlohmann::json SummaryJson(const sim::SimulationSummary& s, const std::string& out, double sim_s,
                           double total_s) {
  nlohmann::json robots = nlohmann::json::array();
  for (const sim::RobotSummary& r : s.robots)
    robots.push_back({{"robot", r.robot},
                      {"start_pose", ToJson(r.start_pose)},
                      {"length_m", r.length_m},
                      {"duration_s", r.duration_s},
                      {"moving_time_s", r.moving_time_s},
                      {"inquiries", r.inquiries}});
  return {{"scenario", s.scenario},
          {"seed", s.seed},
          {"out", out},
          {"tags", s.tags},
          {"tags_ever_detected", s.tags_ever_detected},
          {"floor_area_m2", s.floor_area_m2},
          {"inquiries", s.inquiries},
          {"robots", std::move(robots)},
          {"mean_tags_per_inquiry", s.mean_tags_per_inquiry},
          {"mean_count_per_detection", s.mean_count_per_detection},
          {"reads", s.reads.reads},
          {"reflection_only_reads", s.reads.reflection_only_reads},
          {"max_read_range_m", s.reads.max_range_m},
          {"inventory_changes",
           {{"horizon_h", s.change_horizon_h},
            {slam::TagChangeKindName(slam::TagChangeKind::kMoved), s.tags_moved},
            {slam::TagChangeKindName(slam::TagChangeKind::kMissing), s.tags_removed},
            {slam::TagChangeKindName(slam::TagChangeKind::kAppeared), s.tags_added}}},
          {"simulation_s", sim_s},
          {"total_s", total_s}};
}

int RunSimulate(const SimulateOptions& o) {
  sim::SimulationOptions options;
  options.scenario = o.scenario;
  options.seed = o.seed;
  if (o.robots != 0) options.robots = o.robots;
  if (o.length_m != 0.0) options.length_m = o.length_m;
  options.noise_free_odometry = o.noise_free_odometry;
  if (o.same_direction_probability >= 0.0)
    options.same_direction_probability = o.same_direction_probability;
  options.inventory_changes = o.inventory_changes;
  if (const Status s = sim::ValidateOptions(options); !s.ok()) {
    std::fprintf(stderr, "simulate: %s\n", s.message().c_str());
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  std::fprintf(stderr, "simulating %s (seed %llu)...\n", o.scenario.c_str(),
               static_cast<unsigned long long>(o.seed));
  StatusOr<sim::SimulationResult> result = sim::Simulate(options);
  if (!result.ok()) {
    std::fprintf(stderr, "simulate: %s\n", result.status().ToString().c_str());
    return result.status().code() == StatusCode::kInvalidArgument ? 2 : 1;
  }
  const double sim_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (const Status s = io::WriteDataset(result->dataset, o.out); !s.ok()) {
    std::fprintf(stderr, "simulate: writing %s: %s\n", o.out.c_str(), s.ToString().c_str());
    return 1;
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.json) {
    PrintJson(SummaryJson(result->summary, o.out, sim_s, total_s));
    return 0;
  }
  std::fputs(sim::FormatSummary(result->summary).c_str(), stdout);
  std::printf("wrote %s (simulation %.2f s, total %.2f s)\n", o.out.c_str(), sim_s, total_s);
  return 0;
}

std::string ScenarioList() {
  std::string list;
  for (const auto& n : sim::ScenarioNames()) list += (list.empty() ? "" : "|") + n;
  return list;
}

const CommandRegistration kReg("simulate", [](CLI::App& app) {
  app.description(
      "Simulate robots with wheel odometry and a two-pair UHF RFID reader in a tagged "
      "environment and write a dataset folder (see docs/simulator.md).");
  auto opts = std::make_shared<SimulateOptions>();
  app.add_option("--scenario", opts->scenario, "Environment: " + ScenarioList())
      ->required()
      ->check(CLI::IsMember(sim::ScenarioNames()));
  app.add_option("--seed", opts->seed, "Master random seed; same seed, same dataset")
      ->capture_default_str();
  app.add_option("--out", opts->out, "Dataset folder to write (created if missing)")->required();
  app.add_flag("--json", opts->json, "Print the summary as one JSON document on stdout");
  app.add_option("--robots", opts->robots, "Number of robots (default: 1, warehouse 3)")
      ->check(CLI::Range(1, 100));
  app.add_option("--length", opts->length_m,
                 "Driving length per robot in metres (default: supermarket/sparse drawn in "
                 "68-295, corridor 727, warehouse 250-400)")
      ->check(CLI::Range(1.0, 100000.0));
  app.add_flag("--noise-free-odometry", opts->noise_free_odometry,
               "Odometry without noise or bias (equals ground truth in the odom frame)");
  app.add_option("--same-direction-probability", opts->same_direction_probability,
                 "Loop routes: probability that a loop is driven in the robot's usual sense, so "
                 "that aisles are passed in their usual direction (default: 0.8, "
                 "warehouse-both-ways 0.5; a revisit is opposite with probability 2p(1-p))")
      ->check(CLI::Range(0.0, 1.0));
  AddInventoryChangeFlags(app, &opts->inventory_changes);
  return [opts]() -> int { return RunSimulate(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
