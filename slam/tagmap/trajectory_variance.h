#ifndef TAGFLEET_SLAM_TAGMAP_TRAJECTORY_VARIANCE_H_
#define TAGFLEET_SLAM_TAGMAP_TRAJECTORY_VARIANCE_H_

#include <span>
#include <vector>

namespace tagfleet::slam {

// How fast a trajectory's error grows along the odometry chain between the nodes the optimiser
// pins down (ends of kept loop closures): per coordinate of position and for the heading, the
// variance per metre travelled, and the variance left at a pinned node itself.
struct ChainNoise {
  double position_var_per_m = 0.0;  // m² per m
  double heading_var_per_m = 0.0;   // rad² per m
  double anchor_position_var_m2 = 0.0;
  double anchor_heading_var_rad2 = 0.0;
};

struct PoseVariance {
  double position_m2 = 0.0;  // Of each coordinate (isotropic).
  double heading_rad2 = 0.0;
};

// An approximation of the marginal pose variances of a solved pose graph, for one robot's nodes in
// time order: `path_m` their cumulative path length, `anchored` the nodes a loop closure holds.
// Odometry error is a random walk along the path, so between two anchors at path lengths a < s < b
// the error is a Brownian bridge, with the variance of an open chain of length
// L = (s - a)(b - s) / (b - a); before the first and after the last anchor L is the distance to
// it. A chain of length L has heading variance k_h L and position variance k_p L + k_h L³ / 3
// (the heading's random walk integrated along the path). Without any anchor the first node is one
// (the map frame is fixed there).
std::vector<PoseVariance> ChainVariances(std::span<const double> path_m,
                                         std::span<const char> anchored, const ChainNoise& noise);

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_TAGMAP_TRAJECTORY_VARIANCE_H_
