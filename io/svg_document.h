#ifndef TAGFLEET_IO_SVG_DOCUMENT_H_
#define TAGFLEET_IO_SVG_DOCUMENT_H_

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>

namespace tagfleet::io {

// How a shape is painted. Colours are SVG colours ("#1f77b4", "none").
struct SvgStyle {
  std::string stroke = "none";
  std::string fill = "none";
  double stroke_width_px = 1.0;
  double opacity = 1.0;
  std::string dash = {};  // stroke-dasharray, e.g. "6 3"; empty for a solid line.
};

struct SvgTextStyle {
  double size_px = 12.0;
  std::string fill = "#222";
  std::string anchor = "start";  // start | middle | end
  bool bold = false;
  double rotate_deg = 0.0;  // About the anchor point; -90 for a y-axis label.
};

// `text` with &, <, >, " and ' escaped; control characters, which XML 1.0 forbids, dropped.
std::string EscapeXml(std::string_view text);

// An SVG document in pixel coordinates (origin top left, y down). Elements appear in the order
// drawn, later ones on top. Non-finite coordinates are dropped rather than written.
class SvgDocument {
 public:
  SvgDocument(double width_px, double height_px);

  double width_px() const { return width_px_; }
  double height_px() const { return height_px_; }

  void Rect(double x_px, double y_px, double width_px, double height_px, const SvgStyle& style);
  void Line(double x0_px, double y0_px, double x1_px, double y1_px, const SvgStyle& style);
  void Polyline(std::span<const Eigen::Vector2d> points_px, const SvgStyle& style);
  void Circle(double cx_px, double cy_px, double radius_px, const SvgStyle& style);
  void Text(double x_px, double y_px, std::string_view text, const SvgTextStyle& style);
  // Groups nest; `css_class` names what is inside ("tags", "robot-r1") for readers of the file.
  void BeginGroup(std::string_view css_class);
  // A group whose content is clipped to the given rectangle (e.g. a chart's plot area).
  void BeginClippedGroup(std::string_view css_class, double x_px, double y_px, double width_px,
                         double height_px);
  void EndGroup();

  // The complete document. Open groups are closed.
  std::string Render() const;

 private:
  void AppendStyle(const SvgStyle& style);

  double width_px_;
  double height_px_;
  std::string body_;
  int open_groups_ = 0;
  int clip_count_ = 0;
};

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_SVG_DOCUMENT_H_
