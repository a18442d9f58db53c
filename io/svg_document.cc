#include "io/svg_document.h"

#include <cmath>
#include <cstdio>

namespace tagfleet::io {
namespace {

// Two decimals are a hundredth of a pixel: plenty, and they keep files small.
void AppendNumber(std::string& out, double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  std::string_view text = buffer;
  if (text.find('.') != std::string_view::npos) {
    while (text.back() == '0') text.remove_suffix(1);
    if (text.back() == '.') text.remove_suffix(1);
  }
  if (text == "-0") text = "0";
  out += text;
}

void AppendAttribute(std::string& out, std::string_view name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  AppendNumber(out, v);
  out += '"';
}

void AppendAttribute(std::string& out, std::string_view name, std::string_view v) {
  out += ' ';
  out += name;
  out += "=\"";
  out += EscapeXml(v);
  out += '"';
}

bool Finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (c < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') break;
        out += ch;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width_px, double height_px)
    : width_px_(width_px), height_px_(height_px) {}

void SvgDocument::AppendStyle(const SvgStyle& style) {
  AppendAttribute(body_, "fill", style.fill);
  AppendAttribute(body_, "stroke", style.stroke);
  if (style.stroke != "none") AppendAttribute(body_, "stroke-width", style.stroke_width_px);
  if (style.opacity != 1.0) AppendAttribute(body_, "opacity", style.opacity);
  if (!style.dash.empty()) AppendAttribute(body_, "stroke-dasharray", style.dash);
}

void SvgDocument::Rect(double x_px, double y_px, double width_px, double height_px,
                       const SvgStyle& style) {
  if (!Finite({x_px, y_px, width_px, height_px})) return;
  body_ += "<rect";
  AppendAttribute(body_, "x", x_px);
  AppendAttribute(body_, "y", y_px);
  AppendAttribute(body_, "width", std::max(width_px, 0.0));
  AppendAttribute(body_, "height", std::max(height_px, 0.0));
  AppendStyle(style);
  body_ += "/>\n";
}

void SvgDocument::Line(double x0_px, double y0_px, double x1_px, double y1_px,
                       const SvgStyle& style) {
  if (!Finite({x0_px, y0_px, x1_px, y1_px})) return;
  body_ += "<line";
  AppendAttribute(body_, "x1", x0_px);
  AppendAttribute(body_, "y1", y0_px);
  AppendAttribute(body_, "x2", x1_px);
  AppendAttribute(body_, "y2", y1_px);
  AppendStyle(style);
  body_ += "/>\n";
}

void SvgDocument::Polyline(std::span<const Eigen::Vector2d> points_px, const SvgStyle& style) {
  std::string points;
  size_t count = 0;
  for (const auto& p : points_px) {
    if (!Finite({p.x(), p.y()})) continue;
    if (count++ > 0) points += ' ';
    AppendNumber(points, p.x());
    points += ',';
    AppendNumber(points, p.y());
  }
  if (count == 0) return;
  body_ += "<polyline points=\"";
  body_ += points;
  body_ += '"';
  AppendStyle(style);
  body_ += " stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
}

void SvgDocument::Circle(double cx_px, double cy_px, double radius_px, const SvgStyle& style) {
  if (!Finite({cx_px, cy_px, radius_px})) return;
  body_ += "<circle";
  AppendAttribute(body_, "cx", cx_px);
  AppendAttribute(body_, "cy", cy_px);
  AppendAttribute(body_, "r", std::max(radius_px, 0.0));
  AppendStyle(style);
  body_ += "/>\n";
}

void SvgDocument::Text(double x_px, double y_px, std::string_view text, const SvgTextStyle& style) {
  if (!Finite({x_px, y_px, style.size_px, style.rotate_deg})) return;
  body_ += "<text";
  AppendAttribute(body_, "x", x_px);
  AppendAttribute(body_, "y", y_px);
  AppendAttribute(body_, "font-size", style.size_px);
  AppendAttribute(body_, "fill", style.fill);
  if (style.anchor != "start") AppendAttribute(body_, "text-anchor", style.anchor);
  if (style.bold) AppendAttribute(body_, "font-weight", "bold");
  if (style.rotate_deg != 0.0) {
    std::string transform = "rotate(";
    AppendNumber(transform, style.rotate_deg);
    transform += ' ';
    AppendNumber(transform, x_px);
    transform += ' ';
    AppendNumber(transform, y_px);
    transform += ')';
    AppendAttribute(body_, "transform", transform);
  }
  body_ += '>';
  body_ += EscapeXml(text);
  body_ += "</text>\n";
}

void SvgDocument::BeginGroup(std::string_view css_class) {
  body_ += "<g";
  AppendAttribute(body_, "class", css_class);
  body_ += ">\n";
  ++open_groups_;
}

void SvgDocument::BeginClippedGroup(std::string_view css_class, double x_px, double y_px,
                                    double width_px, double height_px) {
  const std::string id = "clip" + std::to_string(clip_count_++);
  body_ += "<clipPath id=\"" + id + "\"><rect";
  AppendAttribute(body_, "x", x_px);
  AppendAttribute(body_, "y", y_px);
  AppendAttribute(body_, "width", std::max(width_px, 0.0));
  AppendAttribute(body_, "height", std::max(height_px, 0.0));
  body_ += "/></clipPath>\n<g";
  AppendAttribute(body_, "class", css_class);
  body_ += " clip-path=\"url(#" + id + ")\">\n";
  ++open_groups_;
}

void SvgDocument::EndGroup() {
  if (open_groups_ == 0) return;
  body_ += "</g>\n";
  --open_groups_;
}

std::string SvgDocument::Render() const {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"";
  AppendAttribute(out, "width", width_px_);
  AppendAttribute(out, "height", height_px_);
  std::string view_box = "0 0 ";
  AppendNumber(view_box, width_px_);
  view_box += ' ';
  AppendNumber(view_box, height_px_);
  AppendAttribute(out, "viewBox", view_box);
  out += " font-family=\"Helvetica, Arial, sans-serif\">\n";
  out += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += body_;
  for (int i = 0; i < open_groups_; ++i) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace tagfleet::io
