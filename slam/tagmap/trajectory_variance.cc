#include "slam/tagmap/trajectory_variance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagfleet::slam {

std::vector<PoseVariance> ChainVariances(std::span<const double> path_m,
                                         std::span<const char> anchored, const ChainNoise& noise) {
  const size_t n = path_m.size();
  std::vector<PoseVariance> out(n);
  if (n == 0) return out;
  std::vector<size_t> anchors;
  for (size_t i = 0; i < n && i < anchored.size(); ++i)
    if (anchored[i]) anchors.push_back(i);
  if (anchors.empty()) anchors.push_back(0);
  const double inf = std::numeric_limits<double>::infinity();
  size_t next = 0;  // First anchor at or after i.
  for (size_t i = 0; i < n; ++i) {
    while (next < anchors.size() && anchors[next] < i) ++next;
    const double s = path_m[i];
    const double a = next > 0 ? path_m[anchors[next - 1]] : -inf;
    const double b = next < anchors.size() ? path_m[anchors[next]] : inf;
    double length = 0.0;
    if (std::isfinite(a) && std::isfinite(b)) {
      length = b - a > 0.0 ? (s - a) * (b - s) / (b - a) : 0.0;
    } else {
      length = std::isfinite(a) ? s - a : b - s;
    }
    length = std::max(0.0, length);
    out[i].heading_rad2 = noise.anchor_heading_var_rad2 + noise.heading_var_per_m * length;
    out[i].position_m2 = noise.anchor_position_var_m2 + noise.position_var_per_m * length +
                         noise.heading_var_per_m * length * length * length / 3.0;
  }
  return out;
}

}  // namespace tagfleet::slam
