#ifndef TAGFLEET_IO_SVG_CHART_H_
#define TAGFLEET_IO_SVG_CHART_H_

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tagfleet::io {

// One line of a chart, e.g. the residual error of one similarity measure over the threshold.
struct ChartSeries {
  // Members carry initialisers so that designated initialisers may leave any of them out.
  std::string label = {};
  std::vector<double> x = {};
  std::vector<double> y = {};
  // Empty, or one half-length per point: a bar from y - e to y + e (e.g. one standard deviation).
  std::vector<double> y_error = {};
  std::string color = {};  // Empty: PaletteColor(series index).
  bool dashed = false;
  bool markers = true;
};

struct ChartOptions {
  std::string title = {};
  std::string x_label = {};  // With units, e.g. "similarity threshold".
  std::string y_label = {};  // e.g. "mean residual error [m]".
  double width_px = 720.0;
  double height_px = 420.0;
  double legend_width_px = 190.0;  // 0 for no legend.
  // Axis ranges; unset ones fit the data (y starts at 0 when no value or bar goes below 0).
  std::optional<double> x_min = {}, x_max = {}, y_min = {}, y_max = {};
};

// A line chart: x and y axes with ticks and grid lines, several series with optional error bars
// and markers, and a legend. Points with a non-finite coordinate break their line.
std::string RenderLineChart(const ChartOptions& options, std::span<const ChartSeries> series);

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_SVG_CHART_H_
