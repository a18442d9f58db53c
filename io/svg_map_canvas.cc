#include "io/svg_map_canvas.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/axis_ticks.h"

namespace tagfleet::io {
namespace {

constexpr double kTitleHeight_px = 28.0;
constexpr double kLegendRow_px = 18.0;
constexpr double kMaxAspect = 1.25;  // Tallest map area relative to its nominal width.
const SvgStyle kFrameStyle{"#888888", "none", 1.0, 1.0, ""};
const SvgStyle kTickStyle{"#888888", "none", 1.0, 1.0, ""};
const SvgTextStyle kTickText{10.0, "#555555", "middle", false, 0.0};

struct Box {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  void Add(const Eigen::Vector2d& p) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return;
    min_x = std::min(min_x, p.x());
    min_y = std::min(min_y, p.y());
    max_x = std::max(max_x, p.x());
    max_y = std::max(max_y, p.y());
  }
  bool empty() const { return !(min_x <= max_x); }
};

// Widens [lo, hi] by a margin fraction on each side and to at least `min_span`.
void Pad(double& lo, double& hi, double fraction, double min_span) {
  const double span = hi - lo;
  const double pad = std::max(span * fraction, (min_span - span) / 2.0);
  lo -= std::max(pad, 0.0);
  hi += std::max(pad, 0.0);
}

}  // namespace

SvgMapCanvas::SvgMapCanvas(Options options) : options_(std::move(options)) {}

void SvgMapCanvas::Rect(const Eigen::Vector2d& corner0_m, const Eigen::Vector2d& corner1_m,
                        const SvgStyle& style) {
  shapes_.push_back({Kind::kRect, {corner0_m, corner1_m}, 0.0, style, {}, {}});
}

void SvgMapCanvas::Polyline(std::vector<Eigen::Vector2d> points_m, const SvgStyle& style) {
  shapes_.push_back({Kind::kPolyline, std::move(points_m), 0.0, style, {}, {}});
}

void SvgMapCanvas::Marker(const Eigen::Vector2d& center_m, double radius_px,
                          const SvgStyle& style) {
  shapes_.push_back({Kind::kMarker, {center_m}, radius_px, style, {}, {}});
}

void SvgMapCanvas::Text(const Eigen::Vector2d& at_m, std::string text, const SvgTextStyle& style) {
  shapes_.push_back({Kind::kText, {at_m}, 0.0, {}, style, std::move(text)});
}

void SvgMapCanvas::BeginGroup(std::string css_class) {
  shapes_.push_back({Kind::kBeginGroup, {}, 0.0, {}, {}, std::move(css_class)});
}

void SvgMapCanvas::EndGroup() { shapes_.push_back({Kind::kEndGroup, {}, 0.0, {}, {}, {}}); }

void SvgMapCanvas::AddLegend(std::string label, const SvgStyle& style, LegendMark mark) {
  legend_.push_back({std::move(label), style, mark, false});
}

void SvgMapCanvas::AddLegendNote(std::string text) {
  legend_.push_back({std::move(text), {}, LegendMark::kLine, true});
}

std::string SvgMapCanvas::Render() const {
  Box box;
  for (const auto& s : shapes_) {
    if (s.kind == Kind::kText) continue;  // Labels should not stretch the map.
    for (const auto& p : s.points_m) box.Add(p);
  }
  if (box.empty()) box = Box{0.0, 0.0, 1.0, 1.0};
  Pad(box.min_x, box.max_x, 0.03, 1.0);
  Pad(box.min_y, box.max_y, 0.03, 1.0);
  const double span_x = box.max_x - box.min_x;
  const double span_y = box.max_y - box.min_y;
  const double nominal = std::max(options_.plot_width_px, 50.0);
  const double scale = std::min(nominal / span_x, kMaxAspect * nominal / span_y);  // px per m
  const double plot_w = span_x * scale;
  const double plot_h = span_y * scale;

  const double m = options_.margin_px;
  const double left = m;
  const double top = (options_.title.empty() ? 0.0 : kTitleHeight_px) + m * 0.5;
  const double legend_h = static_cast<double>(legend_.size()) * kLegendRow_px + 12.0;
  const double width = left + plot_w + m * 0.5 + options_.legend_width_px + m * 0.25;
  const double height = std::max(top + plot_h + m, top + legend_h + m * 0.5);
  const auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(left + (p.x() - box.min_x) * scale, top + (box.max_y - p.y()) * scale);
  };

  SvgDocument doc(width, height);
  if (!options_.title.empty()) {
    doc.Text(left, kTitleHeight_px * 0.75, options_.title,
             SvgTextStyle{15.0, "#222", "start", true, 0.0});
  }
  doc.Rect(left, top, plot_w, plot_h, kFrameStyle);

  for (const auto& s : shapes_) {
    switch (s.kind) {
      case Kind::kRect: {
        const Eigen::Vector2d a = px(s.points_m[0]);
        const Eigen::Vector2d b = px(s.points_m[1]);
        doc.Rect(std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::abs(b.x() - a.x()),
                 std::abs(b.y() - a.y()), s.style);
        break;
      }
      case Kind::kPolyline: {
        std::vector<Eigen::Vector2d> points;
        points.reserve(s.points_m.size());
        for (const auto& p : s.points_m) points.push_back(px(p));
        doc.Polyline(points, s.style);
        break;
      }
      case Kind::kMarker: {
        const Eigen::Vector2d c = px(s.points_m[0]);
        doc.Circle(c.x(), c.y(), s.radius_px, s.style);
        break;
      }
      case Kind::kText: {
        const Eigen::Vector2d c = px(s.points_m[0]);
        doc.Text(c.x(), c.y(), s.text, s.text_style);
        break;
      }
      case Kind::kBeginGroup:
        doc.BeginGroup(s.text);
        break;
      case Kind::kEndGroup:
        doc.EndGroup();
        break;
    }
  }

  if (options_.axes) {
    doc.BeginGroup("axes");
    const auto x_ticks = NiceTicks(box.min_x, box.max_x, std::max(2, int(plot_w / 90.0)));
    const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
    for (double x : x_ticks) {
      const double sx = left + (x - box.min_x) * scale;
      doc.Line(sx, top + plot_h, sx, top + plot_h + 5.0, kTickStyle);
      doc.Text(sx, top + plot_h + 16.0, FormatTick(x, x_step), kTickText);
    }
    const auto y_ticks = NiceTicks(box.min_y, box.max_y, std::max(2, int(plot_h / 70.0)));
    const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
    SvgTextStyle y_text = kTickText;
    y_text.anchor = "end";
    for (double y : y_ticks) {
      const double sy = top + (box.max_y - y) * scale;
      doc.Line(left - 5.0, sy, left, sy, kTickStyle);
      doc.Text(left - 7.0, sy + 3.5, FormatTick(y, y_step), y_text);
    }
    doc.Text(left + plot_w, top + plot_h + 30.0, "x [m]",
             SvgTextStyle{11.0, "#555", "end", false, 0.0});
    doc.Text(left - 34.0, top, "y [m]", SvgTextStyle{11.0, "#555", "start", false, -90.0});
    doc.EndGroup();
  }
  if (options_.scale_bar) {
    const double bar_m = NiceStep(span_x, 5);
    const double y = top + plot_h + 32.0;
    doc.BeginGroup("scale-bar");
    doc.Line(left, y, left + bar_m * scale, y, SvgStyle{"#222", "none", 3.0, 1.0, ""});
    doc.Text(left + bar_m * scale + 6.0, y + 4.0, FormatTick(bar_m, bar_m) + " m",
             SvgTextStyle{11.0, "#222", "start", false, 0.0});
    doc.EndGroup();
  }
  if (!legend_.empty() && options_.legend_width_px > 0.0) {
    doc.BeginGroup("legend");
    const double x0 = left + plot_w + m * 0.5;
    double y = top + 10.0;
    for (const auto& e : legend_) {
      if (e.note) {
        doc.Text(x0, y + 4.0, e.label, SvgTextStyle{10.5, "#555", "start", false, 0.0});
      } else {
        switch (e.mark) {
          case LegendMark::kLine:
            doc.Line(x0, y, x0 + 26.0, y, e.style);
            break;
          case LegendMark::kDot:
            doc.Circle(x0 + 13.0, y, 3.5, e.style);
            break;
          case LegendMark::kBox:
            doc.Rect(x0 + 4.0, y - 6.0, 18.0, 12.0, e.style);
            break;
        }
        doc.Text(x0 + 34.0, y + 4.0, e.label, SvgTextStyle{11.5, "#222", "start", false, 0.0});
      }
      y += kLegendRow_px;
    }
    doc.EndGroup();
  }
  return doc.Render();
}

}  // namespace tagfleet::io
