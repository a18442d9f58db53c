#include "services/mapper/trajectory_window.h"

#include <cstdint>

namespace tagfleet::mapper {

void KeepNewestNodes(transport::TrajectoryMsg& msg, size_t max_nodes) {
  slam::Trajectory& nodes = msg.nodes;
  if (nodes.size() <= max_nodes) return;
  const size_t drop = nodes.size() - max_nodes;
  nodes.stamps_s.erase(nodes.stamps_s.begin(), nodes.stamps_s.begin() + drop);
  nodes.poses.erase(nodes.poses.begin(), nodes.poses.begin() + drop);
  msg.omitted_nodes += static_cast<uint32_t>(drop);
}

}  // namespace tagfleet::mapper
