// `tagfleet evaluate-trajectory`: scores a trajectory (odometry or an estimate) against ground
// truth with the paper's metric, the mean Cartesian residual per node after rigid alignment.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "io/dataset.h"
#include "method/trajectory_inputs.h"
#include "slam/eval/trajectory_evaluation.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct EvaluateTrajectoryOptions {
  std::string dataset;
  std::string estimated;
  bool json = false;
};

constexpr char kOdometryVerdict[] =
    "Meaningful for odometry: per robot and pooled (each robot aligned on its own).\n"
    "With several robots, joint fits one transform to unrelated odom frames and says nothing.";
constexpr char kEstimateVerdict[] =
    "Meaningful for a fleet estimate: joint (one alignment for all robots), which also judges\n"
    "whether the robots' trajectories agree with each other; per robot and pooled ignore that.";

struct SkippedNodes {
  size_t outside_span = 0;   // Robots with ground truth, stamps beyond its time span.
  size_t without_truth = 0;  // Robots that have no ground truth at all.
};

SkippedNodes CountSkipped(const slam::FleetEvaluation& e) {
  SkippedNodes n;
  for (const auto& r : e.robots)
    (r.has_ground_truth ? n.outside_span : n.without_truth) += r.num_skipped;
  return n;
}

void PrintRow(const std::string& name, const slam::ErrorStats& s, size_t skipped,
              const std::string& note) {
  fmt::print("{:<16} {:>7} {:>8} {:>9.3f} {:>9.3f} {:>9.3f} {:>12.4f}{}{}\n", name, s.num_nodes,
             skipped, s.mean_m, s.rmse_m, s.max_m, s.heading_mean_abs_rad, note.empty() ? "" : "  ",
             note);
}

void PrintTable(const EvaluateTrajectoryOptions& o, const slam::FleetEvaluation& e, bool odometry) {
  if (odometry) {
    fmt::print("Odometry at the inquiry stamps of {} vs ground truth\n", o.dataset);
  } else {
    fmt::print("Estimate {} vs ground truth of {}\n", o.estimated, o.dataset);
  }
  fmt::print(
      "Rigid 2-D least-squares alignment (rotation and translation), ground truth\n"
      "interpolated at each node's stamp; residuals in metres, heading in radians.\n\n");
  fmt::print("{:<16} {:>7} {:>8} {:>9} {:>9} {:>9} {:>12}\n", "robot", "nodes", "skipped", "mean_m",
             "rmse_m", "max_m", "heading_rad");
  for (const auto& r : e.robots) {
    PrintRow(r.robot, r.stats, r.num_skipped, r.has_ground_truth ? "" : "(no ground truth)");
  }
  PrintRow("pooled", e.pooled, e.num_skipped, "each robot aligned on its own");
  PrintRow("joint", e.joint, e.num_skipped, "one alignment for all robots");
  fmt::print("\n{}\n", odometry ? kOdometryVerdict : kEstimateVerdict);
}

nlohmann::json ToJson(const EvaluateTrajectoryOptions& o, const slam::FleetEvaluation& e,
                      bool odometry) {
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : e.robots) {
    nlohmann::json robot = tools::ToJson(r.stats);
    robot["robot"] = r.robot;
    robot["has_ground_truth"] = r.has_ground_truth;
    robot["skipped"] = r.num_skipped;
    robot["alignment"] = tools::ToJson(r.alignment);
    robot["joint"] = tools::ToJson(r.joint_stats);
    robots.push_back(std::move(robot));
  }
  nlohmann::json joint = tools::ToJson(e.joint);
  joint["alignment"] = tools::ToJson(e.joint_alignment);
  return {{"dataset", o.dataset},
          {"source", odometry ? "odometry" : "estimated"},
          {"estimated", odometry ? nlohmann::json(nullptr) : nlohmann::json(o.estimated)},
          {"skipped_outside_ground_truth_span", CountSkipped(e).outside_span},
          {"skipped_without_ground_truth", CountSkipped(e).without_truth},
          {"meaningful", odometry ? "pooled" : "joint"},
          {"robots", std::move(robots)},
          {"pooled", tools::ToJson(e.pooled)},
          {"joint", std::move(joint)}};
}

int Run(const EvaluateTrajectoryOptions& o) {
  fmt::print(stderr, "reading dataset {}\n", o.dataset);
  StatusOr<io::Dataset> dataset = io::ReadDataset(o.dataset);
  if (!dataset.ok()) {
    fmt::print(stderr, "evaluate-trajectory: {}\n", dataset.status().message());
    return 1;
  }
  if (!dataset->has_ground_truth()) {
    fmt::print(stderr, "evaluate-trajectory: {} has no {}: nothing to evaluate against\n",
               o.dataset, io::kGroundTruthFile);
    return 1;
  }
  const bool odometry = o.estimated.empty();
  std::vector<slam::RobotTrajectory> estimates;
  if (odometry) {
    estimates = method::OdometryAtInquiries(*dataset);
  } else {
    StatusOr<std::vector<slam::RobotTrajectory>> read =
        method::ReadEstimatedTrajectories(o.estimated);
    if (!read.ok()) {
      fmt::print(stderr, "evaluate-trajectory: {}\n", read.status().message());
      return 1;
    }
    estimates = std::move(*read);
  }
  const slam::FleetEvaluation e =
      slam::EvaluateTrajectories(estimates, method::GroundTruthTrajectories(*dataset));
  const SkippedNodes skipped = CountSkipped(e);
  for (const auto& r : e.robots) {
    if (!r.has_ground_truth) {
      fmt::print(stderr, "warning: robot \"{}\" has no ground truth; its {} node(s) are skipped\n",
                 r.robot, r.num_skipped);
    }
  }
  if (skipped.outside_span > 0) {
    fmt::print(stderr, "{} node(s) outside the ground truth's time span skipped\n",
               skipped.outside_span);
  }
  if (e.joint.num_nodes == 0) {
    fmt::print(stderr, "evaluate-trajectory: no node lies within the ground truth\n");
    return 1;
  }
  if (o.json) {
    PrintJson(ToJson(o, e, odometry));
  } else {
    PrintTable(o, e, odometry);
  }
  return 0;
}

}  // namespace

static const CommandRegistration kReg("evaluate-trajectory", [](CLI::App& app) {
  app.description(
      "Mean Cartesian residual per node (and RMSE, max) of a trajectory after rigid 2-D "
      "alignment to ground truth: per robot, pooled and jointly. Without --estimated, scores "
      "the odometry at the inquiry stamps.");
  auto opts = std::make_shared<EvaluateTrajectoryOptions>();
  app.add_option("--dataset", opts->dataset, "Dataset folder with ground_truth.csv")->required();
  app.add_option("--estimated", opts->estimated,
                 "Estimated trajectories (robot,t,x,y,theta CSV in the map frame)");
  app.add_flag("--json", opts->json, "Print the result as JSON");
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace tagfleet::tools
