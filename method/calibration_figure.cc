#include "method/calibration_figure.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "io/svg_chart.h"

namespace tagfleet::method {

std::string RenderCalibrationFigure(const io::CalibrationModel& model) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  io::ChartSeries distance;
  distance.label = "sigma distance [m]";
  io::ChartSeries angle;
  angle.label = "sigma angle [rad]";
  angle.dashed = true;
  for (const slam::CalibrationBin& b : model.calibration.bins()) {
    const double centre = 0.5 * (b.lo + b.hi);
    distance.x.push_back(centre);
    angle.x.push_back(centre);
    distance.y.push_back(b.usable ? b.sigma_distance_m() : kNaN);
    angle.y.push_back(b.usable ? b.sigma_angle_rad() : kNaN);
  }
  const double width = model.bin_width > 0.0 ? model.bin_width : 0.1;
  const double paper_x = std::floor(kPaperExampleSimilarity / width + 1e-9) * width + 0.5 * width;
  io::ChartSeries paper_d;
  paper_d.label = fmt::format("paper: {} m at S={}", kPaperExampleSigmaM, kPaperExampleSimilarity);
  paper_d.x = {paper_x};
  paper_d.y = {kPaperExampleSigmaM};
  paper_d.color = "#000000";
  io::ChartSeries paper_a;
  paper_a.label =
      fmt::format("paper: {} rad at S={}", kPaperExampleSigmaRad, kPaperExampleSimilarity);
  paper_a.x = {paper_x};
  paper_a.y = {kPaperExampleSigmaRad};
  paper_a.color = "#888888";
  io::ChartOptions options;
  options.title = fmt::format("Fig. 1 right: displacement spread vs S_{} (theta_D = {} m)",
                              slam::SimilarityMeasureName(model.measure), model.theta_d_m);
  options.x_label = fmt::format("similarity S_{} (bin centre, bins of {})",
                                slam::SimilarityMeasureName(model.measure), width);
  options.y_label = "standard deviation";
  options.x_min = 0.0;
  options.x_max = 1.0;
  options.legend_width_px = 230.0;
  const std::vector<io::ChartSeries> series = {distance, angle, paper_d, paper_a};
  return io::RenderLineChart(options, series);
}

}  // namespace tagfleet::method
