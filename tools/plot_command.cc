// `tagfleet plot`: an SVG picture of a dataset like the paper's Fig. 2: racks, tags, ground
// truth (GT), odometry (ODO) and optionally an estimate (EST), each robot in its own colour.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "io/text_file.h"
#include "io/trajectory_plot.h"
#include "method/trajectory_inputs.h"
#include "slam/eval/trajectory_evaluation.h"
#include "tools/command_registry.h"

namespace tagfleet::tools {
namespace {

struct PlotOptions {
  std::string dataset;
  std::string out;
  std::string estimated;
  std::vector<std::string> robots;
  std::string title;
  double width_px = 900.0;
};

std::vector<Eigen::Vector2d> Points(const slam::Trajectory& t, const slam::Pose2& transform) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(t.size());
  for (const auto& p : t.poses) points.push_back(transform.TransformPoint(p.translation()));
  return points;
}

const slam::Trajectory* Find(const std::vector<slam::RobotTrajectory>& list,
                             const std::string& robot) {
  for (const auto& r : list) {
    if (r.robot == robot) return &r.trajectory;
  }
  return nullptr;
}

int Run(const PlotOptions& o) {
  if (o.width_px < 100.0 || o.width_px > 20000.0) {
    fmt::print(stderr, "plot: --width-px must lie in [100, 20000]\n");
    return 2;
  }
  fmt::print(stderr, "reading dataset {}\n", o.dataset);
  StatusOr<io::Dataset> dataset = io::ReadDataset(o.dataset);
  if (!dataset.ok()) {
    fmt::print(stderr, "plot: {}\n", dataset.status().message());
    return 1;
  }
  std::vector<std::string> robots = dataset->Robots();
  for (const auto& r : o.robots) {
    if (std::find(robots.begin(), robots.end(), r) == robots.end()) {
      fmt::print(stderr, "plot: robot \"{}\" is not in {}\n", r, o.dataset);
      return 1;
    }
  }
  if (!o.robots.empty()) robots = o.robots;

  const bool has_truth = dataset->has_ground_truth();
  const auto truth = method::GroundTruthTrajectories(*dataset);
  const auto odometry = method::OdometryTrajectories(*dataset);
  const auto nodes = method::OdometryAtInquiries(*dataset);

  io::TrajectoryPlot plot;
  plot.title = o.title.empty() ? o.dataset : o.title;
  plot.width_px = o.width_px;
  plot.layout = dataset->layout;
  for (const auto& t : dataset->tag_truth) plot.tags_m.emplace_back(t.x_m, t.y_m);
  plot.odometry_note = has_truth ? "odometry, aligned to GT per robot"
                                 : "odometry, own odom frames (no GT to align)";

  for (const auto& robot : robots) {
    const slam::Trajectory* gt = Find(truth, robot);
    if (gt) plot.paths.push_back({robot, io::PathKind::kGroundTruth, Points(*gt, {})});
    const slam::Trajectory* odo = Find(odometry, robot);
    if (!odo) continue;
    // The same alignment evaluate-trajectory uses: odometry at the inquiry stamps.
    slam::Pose2 alignment;
    if (gt) {
      const slam::Trajectory* at_nodes = Find(nodes, robot);
      std::optional<slam::Pose2> fit;
      if (at_nodes && !at_nodes->empty()) fit = slam::AlignTrajectory(*at_nodes, *gt);
      if (!fit) fit = slam::AlignTrajectory(*odo, *gt);
      if (fit) alignment = *fit;
    }
    plot.paths.push_back({robot, io::PathKind::kOdometry, Points(*odo, alignment)});
  }

  if (!o.estimated.empty()) {
    StatusOr<std::vector<slam::RobotTrajectory>> estimates =
        method::ReadEstimatedTrajectories(o.estimated);
    if (!estimates.ok()) {
      fmt::print(stderr, "plot: {}\n", estimates.status().message());
      return 1;
    }
    // One alignment for all robots of the estimate, as a merged map is judged.
    slam::Pose2 joint;
    plot.estimate_note = "estimate, map frame (no GT to align)";
    if (has_truth) {
      const slam::FleetEvaluation e = slam::EvaluateTrajectories(*estimates, truth);
      if (e.joint.num_nodes > 0) {
        joint = e.joint_alignment;
        plot.estimate_note = "estimate, one alignment to GT for all robots";
      }
    }
    for (const auto& robot : robots) {
      const slam::Trajectory* est = Find(*estimates, robot);
      if (est) plot.paths.push_back({robot, io::PathKind::kEstimate, Points(*est, joint)});
    }
  }

  const Status written = io::WriteTextFileAtomically(o.out, io::RenderTrajectoryPlot(plot));
  if (!written.ok()) {
    fmt::print(stderr, "plot: {}\n", written.message());
    return 1;
  }
  fmt::print(stderr, "wrote {} ({} robots, {} tags, {} layout rectangles)\n", o.out, robots.size(),
             plot.tags_m.size(), plot.layout.size());
  return 0;
}

}  // namespace

static const CommandRegistration kReg("plot", [](CLI::App& app) {
  app.description(
      "Writes an SVG picture of a dataset: layout, tags, ground truth (GT), odometry aligned to "
      "GT per robot (ODO) and optionally an estimate aligned jointly (EST).");
  auto opts = std::make_shared<PlotOptions>();
  app.add_option("--dataset", opts->dataset, "Dataset folder")->required();
  app.add_option("--out", opts->out, "Output SVG file")->required();
  app.add_option("--estimated", opts->estimated,
                 "Estimated trajectories (robot,t,x,y,theta CSV in the map frame)");
  app.add_option("--robot", opts->robots, "Only these robots (repeatable)");
  app.add_option("--title", opts->title, "Picture title (default: the dataset path)");
  app.add_option("--width-px", opts->width_px, "Width of the map area in pixels")
      ->capture_default_str();
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace tagfleet::tools
