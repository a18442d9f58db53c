#include "services/inventory/spatial_index.h"

#include <algorithm>

namespace tagfleet::inventory {

SpatialIndex::SpatialIndex(double cell_size_m)
    : cell_size_m_(
          std::isfinite(cell_size_m) ? std::clamp(cell_size_m, kMinCellSizeM, kMaxCellSizeM) : 2.0),
      inv_cell_size_(1.0 / cell_size_m_) {}

int32_t SpatialIndex::CellCoord(double v_m) const {
  // Clamping keeps a query corner far outside the map (or a radius reaching past the int32
  // range) well defined; such cells hold no points anyway.
  constexpr double kLo = std::numeric_limits<int32_t>::min();
  constexpr double kHi = std::numeric_limits<int32_t>::max();
  const double c = std::floor(v_m * inv_cell_size_);
  if (!(c >= kLo)) return std::numeric_limits<int32_t>::min();
  if (c > kHi) return std::numeric_limits<int32_t>::max();
  return static_cast<int32_t>(c);
}

void SpatialIndex::EraseFromCell(uint64_t cell, uint32_t id) {
  const auto it = cells_.find(cell);
  if (it == cells_.end()) return;
  std::vector<Point>& points = it->second;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].id == id) {
      points[i] = points.back();
      points.pop_back();
      break;
    }
  }
  // Empty cells are dropped so that num_cells() counts occupied cells, which the query's
  // choice between walking its range and walking all cells relies on.
  if (points.empty()) cells_.erase(it);
}

void SpatialIndex::Upsert(uint32_t id, double x_m, double y_m) {
  if (id >= slots_.size()) slots_.resize(static_cast<size_t>(id) + 1);
  Slot& slot = slots_[id];
  const uint64_t cell = Key(CellCoord(x_m), CellCoord(y_m));
  if (slot.present) {
    if (slot.cell == cell) {
      for (Point& p : cells_[cell]) {
        if (p.id == id) {
          p.x_m = x_m;
          p.y_m = y_m;
          return;
        }
      }
    }
    EraseFromCell(slot.cell, id);
  } else {
    ++size_;
  }
  cells_[cell].push_back(Point{id, x_m, y_m});
  slot.present = true;
  slot.cell = cell;
}

bool SpatialIndex::Remove(uint32_t id) {
  if (!Contains(id)) return false;
  EraseFromCell(slots_[id].cell, id);
  slots_[id].present = false;
  --size_;
  return true;
}

}  // namespace tagfleet::inventory
