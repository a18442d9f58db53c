#ifndef TAGFLEET_SIM_LAYOUT_H_
#define TAGFLEET_SIM_LAYOUT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tagfleet::sim {

// Axis-aligned rectangle in the map frame.
struct Rect {
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
  double width_m() const { return x1_m - x0_m; }
  double height_m() const { return y1_m - y0_m; }
  bool Contains(const Eigen::Vector2d& p) const {
    return p.x() >= x0_m && p.x() <= x1_m && p.y() >= y0_m && p.y() <= y1_m;
  }
};

// A shelf block, pallet rack or wall. Radio waves lose `attenuation_db` each time the straight
// path between antenna and tag crosses it (goods and metal shelving absorb and scatter UHF).
// Obstacles are full height: supermarket shelves and pallet racks are taller than the robot.
struct Obstacle {
  std::string kind;  // "shelf", "rack" or "wall"
  Rect rect;
  double attenuation_db = 0.0;
};

// A tag-carrying side of an obstacle: the segment a -> b, with the unit normal pointing into the
// aisle the tags face.
struct ShelfFace {
  Eigen::Vector2d a_m, b_m;
  Eigen::Vector2d outward_normal;
  int obstacle = -1;
  double length_m() const { return (b_m - a_m).norm(); }
};

// Aisle centre lines as a grid graph: node (col, row) sits at the crossing of the col-th aisle
// along y and the row-th aisle along x; neighbours in the grid are joined by straight aisle
// segments. Corridors have rows == 1.
struct WaypointGraph {
  int cols = 0;
  int rows = 0;
  std::vector<Eigen::Vector2d> nodes_m;  // index = row * cols + col

  int Index(int col, int row) const { return row * cols + col; }
  int Col(int node) const { return node % cols; }
  int Row(int node) const { return node / cols; }
  std::vector<int> Neighbours(int node) const;
  size_t size() const { return nodes_m.size(); }
};

struct Layout {
  std::string name;
  Rect floor;  // the walkable area including obstacles, walls outside it
  std::vector<Obstacle> obstacles;
  std::vector<ShelfFace> faces;
  WaypointGraph graph;
  // Nodes where robots start, in the order robots r1, r2, ... take them (cycled if more robots).
  std::vector<int> dock_nodes;

  double FloorAreaM2() const { return floor.width_m() * floor.height_m(); }
  double TotalFaceLengthM() const;
  // Sum of the attenuation of every obstacle that the segment a -> b passes through (2-D).
  double PenetrationLossDb(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // True if p lies inside an obstacle (not in free space).
  bool InsideObstacle(const Eigen::Vector2d& p) const;
};

// A rectangular grid of blocks (shelf islands or rack rows) separated by aisles, with an aisle
// all round and optional storage along the walls. Faces of blocks and of wall storage carry tags.
struct GridLayoutSpec {
  std::string name;
  int block_cols = 1;
  int block_rows = 1;
  double block_size_x_m = 1.0;
  double block_size_y_m = 1.0;
  double aisle_width_x_m = 1.5;         // aisles running along y, between block columns
  double aisle_width_y_m = 1.5;         // aisles running along x, between block rows
  double wall_storage_depth_x_m = 0.0;  // along the walls x = min and x = max (0: none)
  double wall_storage_depth_y_m = 0.0;  // along the walls y = min and y = max (0: none)
  std::string block_kind = "shelf";
  double block_attenuation_db = 10.0;
  double wall_storage_attenuation_db = 10.0;
  double wall_attenuation_db = 15.0;
  // Whether the short ends of blocks carry tags too (supermarket end caps).
  bool tags_on_block_ends = true;
};

Layout BuildGridLayout(const GridLayoutSpec& spec);

// A straight corridor [0, length] x [0, width] between two walls whose inner faces carry tags.
Layout BuildCorridorLayout(const std::string& name, double length_m, double width_m,
                           double wall_attenuation_db);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_LAYOUT_H_
