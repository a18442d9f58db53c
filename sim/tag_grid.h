#ifndef TAGFLEET_SIM_TAG_GRID_H_
#define TAGFLEET_SIM_TAG_GRID_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sim/tag_placement.h"

namespace tagfleet::sim {

// A uniform grid over the tags' horizontal positions, so that finding the tags within reading
// range costs O(tags nearby) rather than O(all tags) with thousands of tags.
class TagGrid {
 public:
  TagGrid(const std::vector<SimTag>& tags, double cell_size_m);
  // Over horizontal positions; item i is xy_m[i].
  TagGrid(std::vector<Eigen::Vector2d> xy_m, double cell_size_m);

  // Indices of the tags within horizontal distance radius_m of center, in a fixed order (cell by
  // cell, then by index), so that callers draw random numbers reproducibly.
  void Query(const Eigen::Vector2d& center, double radius_m, std::vector<uint32_t>* out) const;

 private:
  double cell_size_m_;
  double x0_m_ = 0.0, y0_m_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> cell_start_;  // CSR offsets, size nx_ * ny_ + 1
  std::vector<uint32_t> items_;
  std::vector<Eigen::Vector2d> xy_m_;
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_TAG_GRID_H_
