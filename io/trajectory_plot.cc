#include "io/trajectory_plot.h"

#include <map>

#include "io/svg_map_canvas.h"
#include "io/svg_palette.h"

namespace tagfleet::io {
namespace {

SvgStyle PathStyle(PathKind kind, const std::string& color) {
  switch (kind) {
    case PathKind::kGroundTruth:
      return SvgStyle{color, "none", 1.2, 0.9, ""};
    case PathKind::kOdometry:
      return SvgStyle{color, "none", 1.2, 0.8, "5 3"};
    case PathKind::kEstimate:
      return SvgStyle{color, "none", 2.2, 0.9, ""};
  }
  return {};
}

SvgStyle LayoutStyle(const std::string& kind) {
  if (kind == "wall") return SvgStyle{"#444444", "#777777", 0.8, 1.0, ""};
  return SvgStyle{"#b5b5b5", "#e6e6e6", 0.8, 1.0, ""};
}

const char* KindCode(PathKind kind) {
  switch (kind) {
    case PathKind::kGroundTruth:
      return "GT";
    case PathKind::kOdometry:
      return "ODO";
    case PathKind::kEstimate:
      return "EST";
  }
  return "";
}

}  // namespace

std::string RenderTrajectoryPlot(const TrajectoryPlot& plot) {
  SvgMapCanvas::Options options;
  options.plot_width_px = plot.width_px;
  options.title = plot.title;
  SvgMapCanvas canvas(options);

  canvas.BeginGroup("layout");
  for (const auto& r : plot.layout) {
    canvas.Rect({r.x0_m, r.y0_m}, {r.x1_m, r.y1_m}, LayoutStyle(r.kind));
  }
  canvas.EndGroup();

  const SvgStyle tag_style{"none", "#5a5a5a", 1.0, 0.7, ""};
  canvas.BeginGroup("tags");
  for (const auto& t : plot.tags_m) canvas.Marker(t, 1.6, tag_style);
  canvas.EndGroup();

  std::map<std::string, size_t> robot_index;
  std::vector<std::string> robots;
  bool has_kind[3] = {false, false, false};
  for (const auto& p : plot.paths) {
    if (robot_index.emplace(p.robot, robots.size()).second) robots.push_back(p.robot);
    has_kind[static_cast<int>(p.kind)] = true;
  }
  // Ground truth below odometry below the estimate, so the estimate stays visible.
  for (PathKind kind : {PathKind::kGroundTruth, PathKind::kOdometry, PathKind::kEstimate}) {
    for (const auto& p : plot.paths) {
      if (p.kind != kind || p.points_m.empty()) continue;
      const std::string& color = PaletteColor(robot_index.at(p.robot));
      canvas.BeginGroup(std::string(KindCode(kind)) + " robot-" + p.robot);
      canvas.Polyline(p.points_m, PathStyle(kind, color));
      if (kind == PathKind::kGroundTruth) {
        canvas.Marker(p.points_m.front(), 3.5, SvgStyle{"white", color, 1.0, 1.0, ""});
      }
      canvas.EndGroup();
    }
  }

  for (const auto& robot : robots) {
    const std::string& color = PaletteColor(robot_index.at(robot));
    canvas.AddLegend("robot " + robot, SvgStyle{"none", color, 1.0, 1.0, ""}, LegendMark::kBox);
  }
  const SvgStyle gray_gt = PathStyle(PathKind::kGroundTruth, "#333333");
  if (has_kind[static_cast<int>(PathKind::kGroundTruth)]) {
    canvas.AddLegend("GT  ground truth (o start)", gray_gt, LegendMark::kLine);
  }
  if (has_kind[static_cast<int>(PathKind::kOdometry)]) {
    canvas.AddLegend("ODO " + plot.odometry_note, PathStyle(PathKind::kOdometry, "#333333"),
                     LegendMark::kLine);
  }
  if (has_kind[static_cast<int>(PathKind::kEstimate)]) {
    canvas.AddLegend("EST " + plot.estimate_note, PathStyle(PathKind::kEstimate, "#333333"),
                     LegendMark::kLine);
  }
  if (!plot.tags_m.empty()) canvas.AddLegend("tag", tag_style, LegendMark::kDot);
  if (!plot.layout.empty()) canvas.AddLegend("rack / shelf", LayoutStyle("rack"), LegendMark::kBox);
  return canvas.Render();
}

}  // namespace tagfleet::io
