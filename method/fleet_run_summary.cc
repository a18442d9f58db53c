#include "method/fleet_run_summary.h"

#include <algorithm>
#include <cmath>

#include "io/trajectory_plot.h"
#include "method/trajectory_inputs.h"

namespace tagfleet::method {
namespace {

const slam::Trajectory* Find(const std::vector<slam::RobotTrajectory>& list,
                             const std::string& robot) {
  for (const auto& r : list) {
    if (r.robot == robot) return &r.trajectory;
  }
  return nullptr;
}

std::vector<Eigen::Vector2d> Points(const slam::Trajectory& t, const slam::Pose2& transform) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(t.size());
  for (const auto& p : t.poses) points.push_back(transform.TransformPoint(p.translation()));
  return points;
}

}  // namespace

bool FleetRunSummary::exactly_once() const {
  if (ingestion.empty()) return false;
  return std::all_of(ingestion.begin(), ingestion.end(),
                     [](const IngestionCheck& c) { return c.exact(); });
}

FleetRunSummary SummarizeFleetRun(const io::Dataset& dataset,
                                  const std::vector<slam::RobotTrajectory>& estimates,
                                  double stamp_tolerance_s) {
  FleetRunSummary s;
  for (const std::string& robot : dataset.Robots()) {
    IngestionCheck c;
    c.robot = robot;
    std::vector<double> want;
    for (const slam::Inquiry* q : dataset.InquiriesOf(robot)) want.push_back(q->stamp_s);
    c.inquiries = want.size();
    std::vector<double> got;
    if (const slam::Trajectory* e = Find(estimates, robot)) got = e->stamps_s;
    c.nodes = got.size();
    std::sort(got.begin(), got.end());
    // Both sorted: a merge that pairs each inquiry with at most one node.
    size_t i = 0, j = 0;
    while (i < want.size() && j < got.size()) {
      if (std::abs(want[i] - got[j]) <= stamp_tolerance_s) {
        ++i;
        ++j;
      } else if (want[i] < got[j]) {
        ++c.missing;
        ++i;
      } else {
        ++c.unexpected;
        ++j;
      }
    }
    c.missing += want.size() - i;
    c.unexpected += got.size() - j;
    s.ingestion.push_back(c);
  }
  const std::vector<slam::RobotTrajectory> truth = GroundTruthTrajectories(dataset);
  s.odometry = slam::EvaluateTrajectories(OdometryAtInquiries(dataset), truth);
  s.estimate = slam::EvaluateTrajectories(estimates, truth);
  return s;
}

std::string RenderMergedMap(const io::Dataset& dataset,
                            const std::vector<slam::RobotTrajectory>& estimates,
                            const FleetRunSummary& summary, const std::string& title) {
  io::TrajectoryPlot plot;
  plot.title = title;
  plot.layout = dataset.layout;
  for (const auto& t : dataset.tag_truth) plot.tags_m.emplace_back(t.x_m, t.y_m);
  plot.odometry_note = "odometry, aligned to GT per robot";
  plot.estimate_note = "merged map, one alignment to GT for all robots";
  const std::vector<slam::RobotTrajectory> truth = GroundTruthTrajectories(dataset);
  const std::vector<slam::RobotTrajectory> odometry = OdometryTrajectories(dataset);
  for (const std::string& robot : dataset.Robots()) {
    if (const slam::Trajectory* gt = Find(truth, robot)) {
      plot.paths.push_back({robot, io::PathKind::kGroundTruth, Points(*gt, {})});
    }
    const slam::Trajectory* odo = Find(odometry, robot);
    if (odo == nullptr) continue;
    slam::Pose2 alignment;
    for (const auto& r : summary.odometry.robots) {
      if (r.robot == robot && r.has_ground_truth) alignment = r.alignment;
    }
    plot.paths.push_back({robot, io::PathKind::kOdometry, Points(*odo, alignment)});
  }
  for (const std::string& robot : dataset.Robots()) {
    if (const slam::Trajectory* est = Find(estimates, robot)) {
      plot.paths.push_back(
          {robot, io::PathKind::kEstimate, Points(*est, summary.estimate.joint_alignment)});
    }
  }
  return io::RenderTrajectoryPlot(plot);
}

}  // namespace tagfleet::method
