#include "sim/layout.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::sim {
namespace {

constexpr double kWallThicknessM = 0.2;

// Whether the open segment a -> b passes through the interior of `r` (Liang-Barsky clipping).
bool SegmentCrossesRect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rect& r) {
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - r.x0_m, r.x1_m - a.x(), a.y() - r.y0_m, r.y1_m - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] <= 0.0) return false;  // parallel and outside (or on the boundary)
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 >= t1) return false;
  }
  // Grazing a corner over a vanishing length is not a crossing.
  return (t1 - t0) * d.norm() > 1e-6;
}

void AddFace(Layout& layout, int obstacle, Eigen::Vector2d a, Eigen::Vector2d b,
             Eigen::Vector2d normal) {
  if ((b - a).norm() < 1e-9) return;
  layout.faces.push_back({a, b, normal, obstacle});
}

// Adds the faces of obstacle `index` that look into free space; `which` holds flags for the
// sides (-x, +x, -y, +y).
void AddRectFaces(Layout& layout, int index, bool minus_x, bool plus_x, bool minus_y, bool plus_y) {
  const Rect& r = layout.obstacles[static_cast<size_t>(index)].rect;
  if (minus_x) AddFace(layout, index, {r.x0_m, r.y0_m}, {r.x0_m, r.y1_m}, {-1, 0});
  if (plus_x) AddFace(layout, index, {r.x1_m, r.y0_m}, {r.x1_m, r.y1_m}, {1, 0});
  if (minus_y) AddFace(layout, index, {r.x0_m, r.y0_m}, {r.x1_m, r.y0_m}, {0, -1});
  if (plus_y) AddFace(layout, index, {r.x0_m, r.y1_m}, {r.x1_m, r.y1_m}, {0, 1});
}

void AddOuterWalls(Layout& layout, double attenuation_db) {
  const Rect& f = layout.floor;
  const double t = kWallThicknessM;
  layout.obstacles.push_back(
      {"wall", {f.x0_m - t, f.y0_m - t, f.x1_m + t, f.y0_m}, attenuation_db});
  layout.obstacles.push_back(
      {"wall", {f.x0_m - t, f.y1_m, f.x1_m + t, f.y1_m + t}, attenuation_db});
  layout.obstacles.push_back({"wall", {f.x0_m - t, f.y0_m, f.x0_m, f.y1_m}, attenuation_db});
  layout.obstacles.push_back({"wall", {f.x1_m, f.y0_m, f.x1_m + t, f.y1_m}, attenuation_db});
}

}  // namespace

std::vector<int> WaypointGraph::Neighbours(int node) const {
  std::vector<int> out;
  const int c = Col(node), r = Row(node);
  if (c > 0) out.push_back(Index(c - 1, r));
  if (c + 1 < cols) out.push_back(Index(c + 1, r));
  if (r > 0) out.push_back(Index(c, r - 1));
  if (r + 1 < rows) out.push_back(Index(c, r + 1));
  return out;
}

double Layout::TotalFaceLengthM() const {
  double sum = 0.0;
  for (const ShelfFace& f : faces) sum += f.length_m();
  return sum;
}

double Layout::PenetrationLossDb(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  double loss = 0.0;
  for (const Obstacle& o : obstacles) {
    if (o.attenuation_db > 0.0 && SegmentCrossesRect(a, b, o.rect)) loss += o.attenuation_db;
  }
  return loss;
}

bool Layout::InsideObstacle(const Eigen::Vector2d& p) const {
  return std::any_of(obstacles.begin(), obstacles.end(),
                     [&](const Obstacle& o) { return o.rect.Contains(p); });
}

Layout BuildGridLayout(const GridLayoutSpec& s) {
  Layout layout;
  layout.name = s.name;
  const double wx = s.wall_storage_depth_x_m, wy = s.wall_storage_depth_y_m;
  const double pitch_x = s.block_size_x_m + s.aisle_width_x_m;
  const double pitch_y = s.block_size_y_m + s.aisle_width_y_m;
  const double size_x = 2.0 * wx + s.block_cols * pitch_x + s.aisle_width_x_m;
  const double size_y = 2.0 * wy + s.block_rows * pitch_y + s.aisle_width_y_m;
  layout.floor = {0.0, 0.0, size_x, size_y};

  for (int row = 0; row < s.block_rows; ++row) {
    for (int col = 0; col < s.block_cols; ++col) {
      const double x0 = wx + s.aisle_width_x_m + col * pitch_x;
      const double y0 = wy + s.aisle_width_y_m + row * pitch_y;
      layout.obstacles.push_back({s.block_kind,
                                  {x0, y0, x0 + s.block_size_x_m, y0 + s.block_size_y_m},
                                  s.block_attenuation_db});
      const int index = static_cast<int>(layout.obstacles.size()) - 1;
      // The long sides always face aisles; the short ends are end caps.
      const bool x_long = s.block_size_x_m >= s.block_size_y_m;
      const bool ends = s.tags_on_block_ends;
      AddRectFaces(layout, index, !x_long || ends, !x_long || ends, x_long || ends, x_long || ends);
    }
  }
  // Wall storage: along y walls across the full length, along x walls between them.
  if (wy > 0.0) {
    layout.obstacles.push_back(
        {s.block_kind, {0.0, 0.0, size_x, wy}, s.wall_storage_attenuation_db});
    const int bottom = static_cast<int>(layout.obstacles.size()) - 1;
    layout.faces.push_back({{wx, wy}, {size_x - wx, wy}, {0, 1}, bottom});
    layout.obstacles.push_back(
        {s.block_kind, {0.0, size_y - wy, size_x, size_y}, s.wall_storage_attenuation_db});
    const int top = static_cast<int>(layout.obstacles.size()) - 1;
    layout.faces.push_back({{wx, size_y - wy}, {size_x - wx, size_y - wy}, {0, -1}, top});
  }
  if (wx > 0.0) {
    layout.obstacles.push_back(
        {s.block_kind, {0.0, wy, wx, size_y - wy}, s.wall_storage_attenuation_db});
    const int left = static_cast<int>(layout.obstacles.size()) - 1;
    layout.faces.push_back({{wx, wy}, {wx, size_y - wy}, {1, 0}, left});
    layout.obstacles.push_back(
        {s.block_kind, {size_x - wx, wy, size_x, size_y - wy}, s.wall_storage_attenuation_db});
    const int right = static_cast<int>(layout.obstacles.size()) - 1;
    layout.faces.push_back({{size_x - wx, wy}, {size_x - wx, size_y - wy}, {-1, 0}, right});
  }
  AddOuterWalls(layout, s.wall_attenuation_db);

  WaypointGraph& g = layout.graph;
  g.cols = s.block_cols + 1;
  g.rows = s.block_rows + 1;
  for (int row = 0; row < g.rows; ++row) {
    for (int col = 0; col < g.cols; ++col) {
      g.nodes_m.emplace_back(wx + 0.5 * s.aisle_width_x_m + col * pitch_x,
                             wy + 0.5 * s.aisle_width_y_m + row * pitch_y);
    }
  }
  // Docks on the x = min cross-aisle, spread so that the first few robots start far apart.
  std::vector<int> rows_order;
  for (int step = g.rows; step >= 1; step /= 2) {
    for (int r = 0; r < g.rows; r += step) {
      if (std::find(rows_order.begin(), rows_order.end(), r) == rows_order.end()) {
        rows_order.push_back(r);
      }
    }
    if (step == 1) break;
  }
  for (const int r : rows_order) layout.dock_nodes.push_back(g.Index(0, r));
  return layout;
}

Layout BuildCorridorLayout(const std::string& name, double length_m, double width_m,
                           double wall_attenuation_db) {
  Layout layout;
  layout.name = name;
  layout.floor = {0.0, 0.0, length_m, width_m};
  AddOuterWalls(layout, wall_attenuation_db);
  // Outer walls are pushed in order bottom, top, left, right; the long ones carry the tags.
  layout.faces.push_back({{0.0, 0.0}, {length_m, 0.0}, {0, 1}, 0});
  layout.faces.push_back({{0.0, width_m}, {length_m, width_m}, {0, -1}, 1});
  WaypointGraph& g = layout.graph;
  g.cols = 2;
  g.rows = 1;
  g.nodes_m = {{1.0, 0.5 * width_m}, {length_m - 1.0, 0.5 * width_m}};
  layout.dock_nodes = {0, 1};
  return layout;
}

}  // namespace tagfleet::sim
