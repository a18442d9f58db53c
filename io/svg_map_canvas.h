#ifndef TAGFLEET_IO_SVG_MAP_CANVAS_H_
#define TAGFLEET_IO_SVG_MAP_CANVAS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/svg_document.h"

namespace tagfleet::io {

// How a legend entry shows its style.
enum class LegendMark { kLine, kDot, kBox };

// A picture in map coordinates (m, x right, y up) that fits itself to what was drawn: the view
// is the bounding box of all shapes plus a margin, at equal scale on both axes, with metre ticks
// on the left and bottom edges, a scale bar and a legend on the right.
class SvgMapCanvas {
 public:
  struct Options {
    double plot_width_px = 800.0;  // Width of the map area; the height follows the aspect ratio.
    double margin_px = 48.0;
    double legend_width_px = 300.0;  // 0 for no legend column.
    std::string title;
    bool axes = true;
    bool scale_bar = true;
  };

  explicit SvgMapCanvas(Options options);

  // An axis-aligned rectangle between two opposite corners, in any order.
  void Rect(const Eigen::Vector2d& corner0_m, const Eigen::Vector2d& corner1_m,
            const SvgStyle& style);
  void Polyline(std::vector<Eigen::Vector2d> points_m, const SvgStyle& style);
  // A marker: its centre is in metres, its radius in pixels, so it looks the same at any scale.
  void Marker(const Eigen::Vector2d& center_m, double radius_px, const SvgStyle& style);
  void Text(const Eigen::Vector2d& at_m, std::string text, const SvgTextStyle& style);
  // Starts / ends a named group (SvgDocument::BeginGroup) around the shapes drawn in between.
  void BeginGroup(std::string css_class);
  void EndGroup();

  void AddLegend(std::string label, const SvgStyle& style, LegendMark mark);
  // A legend line without a mark, for explanations ("ODO aligned to GT per robot").
  void AddLegendNote(std::string text);

  std::string Render() const;

 private:
  enum class Kind { kRect, kPolyline, kMarker, kText, kBeginGroup, kEndGroup };
  struct Shape {
    Kind kind;
    std::vector<Eigen::Vector2d> points_m;
    double radius_px = 0.0;
    SvgStyle style;
    SvgTextStyle text_style;
    std::string text;
  };
  struct LegendEntry {
    std::string label;
    SvgStyle style;
    LegendMark mark;
    bool note;
  };

  Options options_;
  std::vector<Shape> shapes_;
  std::vector<LegendEntry> legend_;
};

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_SVG_MAP_CANVAS_H_
