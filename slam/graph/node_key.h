#ifndef TAGFLEET_SLAM_GRAPH_NODE_KEY_H_
#define TAGFLEET_SLAM_GRAPH_NODE_KEY_H_

#include <compare>
#include <cstddef>
#include <cstdint>
#include <string>

namespace tagfleet::slam {

// Names one pose of the fleet's graph: the `index`-th pose of robot `robot`. Keys order by robot,
// then index, so the smallest key of a connected component is a stable anchor.
struct NodeKey {
  uint32_t robot = 0;
  uint32_t index = 0;

  auto operator<=>(const NodeKey&) const = default;

  // "pose 7 of robot 2".
  std::string ToString() const;
};

struct NodeKeyHash {
  size_t operator()(const NodeKey& k) const noexcept {
    return std::hash<uint64_t>{}((static_cast<uint64_t>(k.robot) << 32) | k.index);
  }
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_GRAPH_NODE_KEY_H_
