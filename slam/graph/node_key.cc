#include "slam/graph/node_key.h"

namespace tagfleet::slam {

std::string NodeKey::ToString() const {
  return "pose " + std::to_string(index) + " of robot " + std::to_string(robot);
}

}  // namespace tagfleet::slam
