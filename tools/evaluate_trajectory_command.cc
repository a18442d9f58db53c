// `tagfleet evaluate-trajectory`: scores a trajectory (odometry or an estimate) against ground
// truth with the paper's metric, the mean Cartesian residual per node after rigid alignment.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/dataset.h"
#include "method/trajectory_inputs.h"
#include "slam/eval/relative_pose_error.h"
#include "slam/eval/trajectory_evaluation.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct EvaluateTrajectoryOptions {
  std::string dataset;
  std::string estimated;
  bool json = false;
  double rpe_delta_m = 10.0;
};

// Relative pose error per robot (estimate order) and pooled over the robots.
struct RelativeErrors {
  std::vector<std::pair<std::string, slam::RelativePoseErrorStats>> robots;
  slam::RelativePoseErrorStats pooled;
};

RelativeErrors ComputeRelativeErrors(std::span<const slam::RobotTrajectory> estimates,
                                     std::span<const slam::RobotTrajectory> truth, double delta_m) {
  RelativeErrors out;
  std::vector<slam::RobotPair> pairs;
  for (const slam::RobotTrajectory& e : estimates) {
    for (const slam::RobotTrajectory& t : truth) {
      if (t.robot != e.robot) continue;
      pairs.push_back({&e.trajectory, &t.trajectory});
      out.robots.emplace_back(e.robot,
                              slam::ComputeRelativePoseError(e.trajectory, t.trajectory, delta_m));
    }
  }
  out.pooled = slam::ComputeRelativePoseError(pairs, delta_m);
  return out;
}

nlohmann::json ToJson(const slam::RelativePoseErrorStats& s) {
  return {{"delta_m", s.delta_m},
          {"pairs", s.num_pairs},
          {"translation_mean_m", s.translation_mean_m},
          {"translation_rmse_m", s.translation_rmse_m},
          {"translation_median_m", s.translation_median_m},
          {"translation_max_m", s.translation_max_m},
          {"rotation_mean_rad", s.rotation_mean_rad},
          {"rotation_rmse_rad", s.rotation_rmse_rad},
          {"rotation_max_rad", s.rotation_max_rad}};
}

void PrintRelativeRow(const std::string& name, const slam::RelativePoseErrorStats& s) {
  fmt::print("{:<16} {:>7} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>12.4f} {:>12.4f}\n", name,
             s.num_pairs, s.translation_mean_m, s.translation_rmse_m, s.translation_median_m,
             s.translation_max_m, s.rotation_mean_rad, s.rotation_max_rad);
}

void PrintRelativeTable(const RelativeErrors& r, double delta_m) {
  fmt::print(
      "\nRelative pose error over {:g} m of ground-truth travel (no alignment: each pair in its\n"
      "own frame), translation in metres, rotation in radians.\n\n",
      delta_m);
  fmt::print("{:<16} {:>7} {:>9} {:>9} {:>9} {:>9} {:>12} {:>12}\n", "robot", "pairs", "mean_m",
             "rmse_m", "median_m", "max_m", "rot_mean_rad", "rot_max_rad");
  for (const auto& [robot, s] : r.robots) PrintRelativeRow(robot, s);
  PrintRelativeRow("pooled", r.pooled);
}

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
                      const RelativeErrors& rpe, bool odometry) {
  nlohmann::json robots = nlohmann::json::array();
  for (const auto& r : e.robots) {
    nlohmann::json robot = tools::ToJson(r.stats);
    robot["robot"] = r.robot;
    robot["has_ground_truth"] = r.has_ground_truth;
    robot["skipped"] = r.num_skipped;
    robot["alignment"] = tools::ToJson(r.alignment);
    robot["joint"] = tools::ToJson(r.joint_stats);
    for (const auto& [name, stats] : rpe.robots)
      if (name == r.robot) robot["relative_pose_error"] = ToJson(stats);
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
          {"joint", std::move(joint)},
          {"relative_pose_error", ToJson(rpe.pooled)}};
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
  const std::vector<slam::RobotTrajectory> truth = method::GroundTruthTrajectories(*dataset);
  const slam::FleetEvaluation e = slam::EvaluateTrajectories(estimates, truth);
  const RelativeErrors rpe = ComputeRelativeErrors(estimates, truth, o.rpe_delta_m);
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
    PrintJson(ToJson(o, e, rpe, odometry));
  } else {
    PrintTable(o, e, odometry);
    PrintRelativeTable(rpe, o.rpe_delta_m);
  }
  return 0;
}

}  // namespace

static const CommandRegistration kReg("evaluate-trajectory", [](CLI::App& app) {
  app.description(
      "Mean Cartesian residual per node (and RMSE, max) of a trajectory after rigid 2-D "
      "alignment to ground truth: per robot, pooled and jointly. Without --estimated, scores "
      "the odometry at the inquiry stamps. Also the relative pose error over --rpe-delta-m of "
      "travel, which measures local drift independently of any alignment.");
  auto opts = std::make_shared<EvaluateTrajectoryOptions>();
  app.add_option("--dataset", opts->dataset, "Dataset folder with ground_truth.csv")->required();
  app.add_option("--estimated", opts->estimated,
                 "Estimated trajectories (robot,t,x,y,theta CSV in the map frame)");
  app.add_flag("--json", opts->json, "Print the result as JSON");
  app.add_option("--rpe-delta-m", opts->rpe_delta_m,
                 "Ground-truth path length between the two poses of a relative pose error pair")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace tagfleet::tools
