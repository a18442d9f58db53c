#include "method/sweep_figures.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>

#include "io/svg_chart.h"
#include "io/svg_palette.h"

namespace tagfleet::method {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool InSlice(const SummaryRow& s, const FigureSlice& slice) {
  return s.scenario == slice.scenario && std::abs(s.relaxation - slice.relaxation) < 1e-12 &&
         s.loss.kind == slice.loss.kind &&
         (s.loss.kind == slam::LossKind::kNone || s.loss.scale == slice.loss.scale);
}

size_t MeasureIndex(slam::SimilarityMeasure m) {
  for (size_t i = 0; i < std::size(slam::kAllSimilarityMeasures); ++i)
    if (slam::kAllSimilarityMeasures[i] == m) return i;
  return 0;
}

// One series per (measure, ϑ_D) of the slice, points in summary order (ascending ϑ_S there).
std::vector<io::ChartSeries> Series(const std::vector<SummaryRow>& summary,
                                    const FigureSlice& slice,
                                    const std::function<double(const SummaryRow&)>& y,
                                    const std::function<double(const SummaryRow&)>& y_error) {
  std::vector<io::ChartSeries> out;
  for (const slam::SimilarityMeasure m : slam::kAllSimilarityMeasures) {
    for (size_t k = 0; k < slice.theta_d_m.size(); ++k) {
      io::ChartSeries s;
      s.label =
          fmt::format("S_{}, theta_D {} m", slam::SimilarityMeasureName(m), slice.theta_d_m[k]);
      s.color = io::PaletteColor(MeasureIndex(m));
      s.dashed = k > 0;
      for (const SummaryRow& r : summary) {
        if (!InSlice(r, slice) || r.measure != m ||
            std::abs(r.theta_d_m - slice.theta_d_m[k]) > 1e-9)
          continue;
        s.x.push_back(r.theta_s);
        s.y.push_back(y(r));
        if (y_error) s.y_error.push_back(y_error(r));
      }
      if (!s.x.empty()) out.push_back(std::move(s));
    }
  }
  return out;
}

io::ChartOptions Options(const std::string& title, const std::string& y_label) {
  io::ChartOptions o;
  o.title = title;
  o.x_label = "similarity threshold theta_S";
  o.y_label = y_label;
  o.width_px = 820.0;
  o.height_px = 460.0;
  o.legend_width_px = 230.0;
  o.x_min = 0.0;
  o.x_max = 1.0;
  return o;
}

std::string SliceNote(const FigureSlice& slice) {
  std::string note = fmt::format("{}, relaxation {}", slice.scenario, slice.relaxation);
  if (slice.loss.kind != slam::LossKind::kNone)
    note += fmt::format(", {} loss {}", slam::LossKindName(slice.loss.kind), slice.loss.scale);
  return note;
}

}  // namespace

std::string RenderErrorFigure(const std::vector<SummaryRow>& summary, const FigureSlice& slice) {
  std::vector<io::ChartSeries> series = Series(
      summary, slice, [](const SummaryRow& r) { return r.estimate_error_mean_m; },
      [](const SummaryRow& r) { return r.estimate_error_std_m; });
  // Odometry does not depend on the configuration: one flat reference line.
  double odo = kNaN;
  for (const SummaryRow& r : summary)
    if (InSlice(r, slice)) odo = r.odometry_error_mean_m;
  if (std::isfinite(odo)) {
    io::ChartSeries ref;
    ref.label = fmt::format("odometry ({:.2f} m)", odo);
    ref.x = {0.1, 0.9};
    ref.y = {odo, odo};
    ref.color = "#888888";
    ref.dashed = true;
    ref.markers = false;
    series.push_back(std::move(ref));
  }
  return io::RenderLineChart(Options("Fig. 3: residual error vs theta_S (" + SliceNote(slice) + ")",
                                     "mean residual error per node [m] (bars: std over seeds)"),
                             series);
}

std::string RenderConstraintCountFigure(const std::vector<SummaryRow>& summary,
                                        const FigureSlice& slice) {
  const std::vector<io::ChartSeries> series =
      Series(summary, slice, [](const SummaryRow& r) { return r.constraints_mean; }, {});
  return io::RenderLineChart(
      Options("Fig. 4: loop-closure constraints vs theta_S (" + SliceNote(slice) + ")",
              "mean number of constraints per trajectory"),
      series);
}

std::string RenderConstraintErrorFigure(const std::vector<SummaryRow>& summary,
                                        const FigureSlice& slice) {
  const std::vector<io::ChartSeries> series =
      Series(summary, slice,
             [](const SummaryRow& r) { return r.constraint_error_mean_m.value_or(kNaN); }, {});
  return io::RenderLineChart(
      Options("Fig. 5: constraint error vs theta_S (" + SliceNote(slice) + ")",
              "mean true distance between linked nodes [m]"),
      series);
}

}  // namespace tagfleet::method
