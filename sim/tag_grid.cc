#include "sim/tag_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tagfleet::sim {

namespace {

std::vector<Eigen::Vector2d> HorizontalPositions(const std::vector<SimTag>& tags) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(tags.size());
  for (const SimTag& t : tags) xy.emplace_back(t.position_m.x(), t.position_m.y());
  return xy;
}

}  // namespace

TagGrid::TagGrid(const std::vector<SimTag>& tags, double cell_size_m)
    : TagGrid(HorizontalPositions(tags), cell_size_m) {}

TagGrid::TagGrid(std::vector<Eigen::Vector2d> xy_m, double cell_size_m)
    : cell_size_m_(cell_size_m), xy_m_(std::move(xy_m)) {
  if (xy_m_.empty()) {
    cell_start_ = {0};
    return;
  }
  double x1 = xy_m_[0].x(), y1 = xy_m_[0].y();
  x0_m_ = x1;
  y0_m_ = y1;
  for (const auto& p : xy_m_) {
    x0_m_ = std::min(x0_m_, p.x());
    y0_m_ = std::min(y0_m_, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  nx_ = static_cast<int>((x1 - x0_m_) / cell_size_m_) + 1;
  ny_ = static_cast<int>((y1 - y0_m_) / cell_size_m_) + 1;
  const auto cell_of = [&](const Eigen::Vector2d& p) {
    const int cx = std::clamp(static_cast<int>((p.x() - x0_m_) / cell_size_m_), 0, nx_ - 1);
    const int cy = std::clamp(static_cast<int>((p.y() - y0_m_) / cell_size_m_), 0, ny_ - 1);
    return static_cast<size_t>(cy * nx_ + cx);
  };
  cell_start_.assign(static_cast<size_t>(nx_ * ny_) + 1, 0);
  for (const auto& p : xy_m_) ++cell_start_[cell_of(p) + 1];
  for (size_t i = 1; i < cell_start_.size(); ++i) cell_start_[i] += cell_start_[i - 1];
  items_.resize(xy_m_.size());
  std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (uint32_t i = 0; i < xy_m_.size(); ++i) items_[fill[cell_of(xy_m_[i])]++] = i;
}

void TagGrid::Query(const Eigen::Vector2d& center, double radius_m,
                    std::vector<uint32_t>* out) const {
  out->clear();
  if (items_.empty()) return;
  const int cx0 =
      std::max(0, static_cast<int>(std::floor((center.x() - radius_m - x0_m_) / cell_size_m_)));
  const int cx1 = std::min(
      nx_ - 1, static_cast<int>(std::floor((center.x() + radius_m - x0_m_) / cell_size_m_)));
  const int cy0 =
      std::max(0, static_cast<int>(std::floor((center.y() - radius_m - y0_m_) / cell_size_m_)));
  const int cy1 = std::min(
      ny_ - 1, static_cast<int>(std::floor((center.y() + radius_m - y0_m_) / cell_size_m_)));
  const double r2 = radius_m * radius_m;
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      const size_t cell = static_cast<size_t>(cy * nx_ + cx);
      for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const uint32_t i = items_[k];
        if ((xy_m_[i] - center).squaredNorm() <= r2) out->push_back(i);
      }
    }
  }
}

}  // namespace tagfleet::sim
