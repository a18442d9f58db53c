#ifndef TAGFLEET_IO_TRAJECTORY_PLOT_H_
#define TAGFLEET_IO_TRAJECTORY_PLOT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/dataset.h"

namespace tagfleet::io {

// The three paths of the paper's Fig. 2: odometry (ODO), ground truth (GT), estimate (EST).
enum class PathKind { kGroundTruth, kOdometry, kEstimate };

struct PlotPath {
  std::string robot = {};
  PathKind kind = PathKind::kGroundTruth;
  std::vector<Eigen::Vector2d> points_m = {};  // Already in the map frame (aligned if need be).
};

// A map picture of a dataset: layout rectangles, tags, and per-robot paths, each robot in its
// own colour and each kind in its own line style.
struct TrajectoryPlot {
  std::string title = {};
  std::vector<LayoutRect> layout = {};
  std::vector<Eigen::Vector2d> tags_m = {};
  std::vector<PlotPath> paths = {};
  // Legend text after "ODO" / "EST", saying how the path was brought into the map frame.
  std::string odometry_note = "odometry";
  std::string estimate_note = "estimate";
  double width_px = 900.0;  // Of the map area.
};

std::string RenderTrajectoryPlot(const TrajectoryPlot& plot);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_TRAJECTORY_PLOT_H_
