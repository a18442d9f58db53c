#include "io/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/axis_ticks.h"
#include "io/svg_document.h"
#include "io/svg_palette.h"

namespace tagfleet::io {
namespace {

constexpr double kLeft_px = 68.0;
constexpr double kRight_px = 16.0;
constexpr double kTop_px = 40.0;
constexpr double kBottom_px = 52.0;
constexpr double kErrorCap_px = 4.0;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

double ErrorAt(const ChartSeries& s, size_t i) {
  if (i >= s.y_error.size() || !std::isfinite(s.y_error[i])) return 0.0;
  return std::abs(s.y_error[i]);
}

// Fills unset ends of an axis from the data and makes the range non-empty.
void Resolve(Range data, std::optional<double> lo, std::optional<double> hi, bool zero_based,
             double& out_lo, double& out_hi) {
  if (data.lo > data.hi) data = Range{0.0, 1.0};
  out_lo = lo.value_or(zero_based && data.lo >= 0.0 ? 0.0 : data.lo);
  out_hi = hi.value_or(data.hi);
  if (!(out_hi > out_lo)) {
    const double pad = std::max(std::abs(out_lo) * 0.1, 1.0);
    if (!hi) {
      out_hi = out_lo + pad;
    } else {
      out_lo = out_hi - pad;
    }
  }
  if (zero_based && !hi) out_hi += (out_hi - out_lo) * 0.05;
}

}  // namespace

std::string RenderLineChart(const ChartOptions& options, std::span<const ChartSeries> series) {
  Range xs, ys;
  for (const auto& s : series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xs.Add(s.x[i]);
      ys.Add(s.y[i] - ErrorAt(s, i));
      ys.Add(s.y[i] + ErrorAt(s, i));
    }
  }
  double x_lo, x_hi, y_lo, y_hi;
  Resolve(xs, options.x_min, options.x_max, false, x_lo, x_hi);
  Resolve(ys, options.y_min, options.y_max, true, y_lo, y_hi);

  const double legend_w = series.empty() ? 0.0 : options.legend_width_px;
  const double plot_w = std::max(options.width_px - kLeft_px - kRight_px - legend_w, 60.0);
  const double plot_h = std::max(options.height_px - kTop_px - kBottom_px, 60.0);
  const auto sx = [&](double x) { return kLeft_px + (x - x_lo) / (x_hi - x_lo) * plot_w; };
  const auto sy = [&](double y) { return kTop_px + (y_hi - y) / (y_hi - y_lo) * plot_h; };

  SvgDocument doc(kLeft_px + plot_w + kRight_px + legend_w, kTop_px + plot_h + kBottom_px);
  if (!options.title.empty()) {
    doc.Text(kLeft_px, 24.0, options.title, SvgTextStyle{15.0, "#222", "start", true, 0.0});
  }

  doc.BeginGroup("axes");
  const SvgStyle grid{"#e3e3e3", "none", 1.0, 1.0, ""};
  const SvgStyle axis{"#666666", "none", 1.0, 1.0, ""};
  const auto x_ticks = NiceTicks(x_lo, x_hi, std::max(2, int(plot_w / 80.0)));
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : x_hi - x_lo;
  for (double x : x_ticks) {
    doc.Line(sx(x), kTop_px, sx(x), kTop_px + plot_h, grid);
    doc.Line(sx(x), kTop_px + plot_h, sx(x), kTop_px + plot_h + 5.0, axis);
    doc.Text(sx(x), kTop_px + plot_h + 18.0, FormatTick(x, x_step),
             SvgTextStyle{11.0, "#444", "middle", false, 0.0});
  }
  const auto y_ticks = NiceTicks(y_lo, y_hi, std::max(2, int(plot_h / 55.0)));
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : y_hi - y_lo;
  for (double y : y_ticks) {
    doc.Line(kLeft_px, sy(y), kLeft_px + plot_w, sy(y), grid);
    doc.Line(kLeft_px - 5.0, sy(y), kLeft_px, sy(y), axis);
    doc.Text(kLeft_px - 8.0, sy(y) + 4.0, FormatTick(y, y_step),
             SvgTextStyle{11.0, "#444", "end", false, 0.0});
  }
  doc.Line(kLeft_px, kTop_px + plot_h, kLeft_px + plot_w, kTop_px + plot_h, axis);
  doc.Line(kLeft_px, kTop_px, kLeft_px, kTop_px + plot_h, axis);
  doc.Text(kLeft_px + plot_w / 2.0, kTop_px + plot_h + 40.0, options.x_label,
           SvgTextStyle{12.0, "#222", "middle", false, 0.0});
  doc.Text(18.0, kTop_px + plot_h / 2.0, options.y_label,
           SvgTextStyle{12.0, "#222", "middle", false, -90.0});
  doc.EndGroup();

  for (size_t k = 0; k < series.size(); ++k) {
    const ChartSeries& s = series[k];
    const std::string& color = s.color.empty() ? PaletteColor(k) : s.color;
    const SvgStyle line{color, "none", 2.0, 1.0, s.dashed ? "6 4" : ""};
    const SvgStyle bar{color, "none", 1.2, 1.0, ""};
    const SvgStyle dot{color, color, 1.0, 1.0, ""};
    doc.BeginClippedGroup("series", kLeft_px - kErrorCap_px, kTop_px - 4.0,
                          plot_w + 2.0 * kErrorCap_px, plot_h + 8.0);
    std::vector<Eigen::Vector2d> run;
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i <= n; ++i) {
      const bool valid = i < n && std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      if (valid) run.emplace_back(sx(s.x[i]), sy(s.y[i]));
      if (!valid && !run.empty()) {
        doc.Polyline(run, line);
        run.clear();
      }
    }
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = ErrorAt(s, i);
      if (e > 0.0) {
        const double x = sx(s.x[i]);
        doc.Line(x, sy(s.y[i] - e), x, sy(s.y[i] + e), bar);
        doc.Line(x - kErrorCap_px, sy(s.y[i] - e), x + kErrorCap_px, sy(s.y[i] - e), bar);
        doc.Line(x - kErrorCap_px, sy(s.y[i] + e), x + kErrorCap_px, sy(s.y[i] + e), bar);
      }
      if (s.markers) doc.Circle(sx(s.x[i]), sy(s.y[i]), 3.0, dot);
    }
    doc.EndGroup();
  }

  if (legend_w > 0.0) {
    doc.BeginGroup("legend");
    const double x0 = kLeft_px + plot_w + kRight_px;
    for (size_t k = 0; k < series.size(); ++k) {
      const ChartSeries& s = series[k];
      const std::string& color = s.color.empty() ? PaletteColor(k) : s.color;
      const double y = kTop_px + 8.0 + 20.0 * static_cast<double>(k);
      doc.Line(x0, y, x0 + 26.0, y, SvgStyle{color, "none", 2.0, 1.0, s.dashed ? "6 4" : ""});
      if (s.markers) doc.Circle(x0 + 13.0, y, 3.0, SvgStyle{color, color, 1.0, 1.0, ""});
      doc.Text(x0 + 34.0, y + 4.0, s.label, SvgTextStyle{11.5, "#222", "start", false, 0.0});
    }
    doc.EndGroup();
  }
  return doc.Render();
}

}  // namespace tagfleet::io
