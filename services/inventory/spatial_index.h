#ifndef TAGFLEET_SERVICES_INVENTORY_SPATIAL_INDEX_H_
#define TAGFLEET_SERVICES_INVENTORY_SPATIAL_INDEX_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace tagfleet::inventory {

// Points (id, x, y) in a uniform grid of square cells, hashed by cell.
//
// Why a grid and not a k-d tree or R-tree: the mapper re-estimates tags continuously, so points
// move all the time, and a grid moves a point in O(1) (out of one cell vector, into another)
// where a k-d tree degrades or needs rebuilding. Tag density on warehouse shelves is bounded
// (a few tags per m²), so with cells of a couple of metres a cell holds a bounded number of
// points and a query costs O(cells it covers + points in them). A query that covers more cells
// than are occupied walks the occupied cells instead, so even a 1000 m radius over a small map
// costs O(occupied cells), not O(area).
//
// Ids index a dense vector: they should be small integers (the tag store's slot numbers).
// Coordinates must be finite; cells are computed in 32-bit integers, which is exact for
// |coordinate| / cell_size below 2^31 (the transport bounds coordinates to 10^6 m).
// Not thread-safe.
class SpatialIndex {
 public:
  static constexpr double kMinCellSizeM = 0.01;
  static constexpr double kMaxCellSizeM = 10000.0;

  // cell_size_m is clamped to [kMinCellSizeM, kMaxCellSizeM].
  explicit SpatialIndex(double cell_size_m = 2.0);

  // Adds the point, or moves it if the id is present.
  void Upsert(uint32_t id, double x_m, double y_m);
  // False if the id was absent.
  bool Remove(uint32_t id);
  bool Contains(uint32_t id) const { return id < slots_.size() && slots_[id].present; }

  // f(id, x_m, y_m) for every point with x0 <= x <= x1 and y0 <= y <= y1 (closed box), in no
  // particular order. Nothing when x0 > x1 or y0 > y1.
  template <typename F>
  void ForEachInBox(double x0_m, double y0_m, double x1_m, double y1_m, F&& f) const;
  // f(id, x_m, y_m) for every point with (x - cx)² + (y - cy)² <= r² (closed disc).
  template <typename F>
  void ForEachInDisc(double cx_m, double cy_m, double radius_m, F&& f) const;

  size_t size() const { return size_; }
  size_t num_cells() const { return cells_.size(); }
  double cell_size_m() const { return cell_size_m_; }

 private:
  struct Point {
    uint32_t id;
    double x_m;
    double y_m;
  };
  struct Slot {
    bool present = false;
    uint64_t cell = 0;
  };

  int32_t CellCoord(double v_m) const;
  static uint64_t Key(int32_t ix, int32_t iy) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32) | static_cast<uint32_t>(iy);
  }
  static int32_t KeyX(uint64_t key) {
    return static_cast<int32_t>(static_cast<uint32_t>(key >> 32));
  }
  static int32_t KeyY(uint64_t key) { return static_cast<int32_t>(static_cast<uint32_t>(key)); }
  void EraseFromCell(uint64_t cell, uint32_t id);

  // Visits the cells whose index lies in [ix0, ix1] × [iy0, iy1].
  template <typename F>
  void ForEachCellIn(int32_t ix0, int32_t iy0, int32_t ix1, int32_t iy1, F&& f) const;

  double cell_size_m_;
  double inv_cell_size_;
  std::unordered_map<uint64_t, std::vector<Point>> cells_;
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

template <typename F>
void SpatialIndex::ForEachCellIn(int32_t ix0, int32_t iy0, int32_t ix1, int32_t iy1, F&& f) const {
  const double covered =
      (static_cast<double>(ix1) - ix0 + 1.0) * (static_cast<double>(iy1) - iy0 + 1.0);
  if (covered > static_cast<double>(cells_.size())) {
    for (const auto& [key, points] : cells_) {
      const int32_t ix = KeyX(key), iy = KeyY(key);
      if (ix >= ix0 && ix <= ix1 && iy >= iy0 && iy <= iy1) f(points);
    }
    return;
  }
  for (int64_t ix = ix0; ix <= ix1; ++ix) {
    for (int64_t iy = iy0; iy <= iy1; ++iy) {
      const auto it = cells_.find(Key(static_cast<int32_t>(ix), static_cast<int32_t>(iy)));
      if (it != cells_.end()) f(it->second);
    }
  }
}

template <typename F>
void SpatialIndex::ForEachInBox(double x0_m, double y0_m, double x1_m, double y1_m, F&& f) const {
  if (!(x0_m <= x1_m) || !(y0_m <= y1_m) || size_ == 0) return;
  ForEachCellIn(CellCoord(x0_m), CellCoord(y0_m), CellCoord(x1_m), CellCoord(y1_m),
                [&](const std::vector<Point>& points) {
                  for (const Point& p : points) {
                    if (p.x_m >= x0_m && p.x_m <= x1_m && p.y_m >= y0_m && p.y_m <= y1_m) {
                      f(p.id, p.x_m, p.y_m);
                    }
                  }
                });
}

template <typename F>
void SpatialIndex::ForEachInDisc(double cx_m, double cy_m, double radius_m, F&& f) const {
  if (!(radius_m >= 0.0) || size_ == 0) return;
  const double r2 = radius_m * radius_m;
  // cx ± r is rounded, while the exact test below is not; the margin keeps a point on the
  // circle from falling into a cell the range missed.
  const double reach = radius_m * (1.0 + 1e-12) + 1e-9;
  ForEachCellIn(CellCoord(cx_m - reach), CellCoord(cy_m - reach), CellCoord(cx_m + reach),
                CellCoord(cy_m + reach), [&](const std::vector<Point>& points) {
                  for (const Point& p : points) {
                    const double dx = p.x_m - cx_m, dy = p.y_m - cy_m;
                    if (dx * dx + dy * dy <= r2) f(p.id, p.x_m, p.y_m);
                  }
                });
}

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_SPATIAL_INDEX_H_
