#ifndef TAGFLEET_IO_ROBOT_ORDER_H_
#define TAGFLEET_IO_ROBOT_ORDER_H_

#include <algorithm>
#include <string>
#include <unordered_map>
#include <vector>

namespace tagfleet::io {

// Robot ids of `items` (anything with a `robot` member) in order of first appearance.
template <typename T>
std::vector<std::string> RobotsInOrder(const std::vector<T>& items) {
  std::vector<std::string> robots;
  std::unordered_map<std::string, size_t> seen;
  for (const T& item : items) {
    if (seen.emplace(item.robot, robots.size()).second) robots.push_back(item.robot);
  }
  return robots;
}

// Stable sort into the dataset's canonical order: grouped by robot, robots in the order of
// `robot_order` (robots not listed follow in order of first appearance), each robot by stamp.
template <typename T>
void SortByRobotThenStamp(std::vector<T>& items, const std::vector<std::string>& robot_order) {
  std::unordered_map<std::string, size_t> rank;
  for (const auto& robot : robot_order) rank.emplace(robot, rank.size());
  for (const T& item : items) rank.emplace(item.robot, rank.size());
  std::stable_sort(items.begin(), items.end(), [&rank](const T& a, const T& b) {
    const size_t ra = rank.at(a.robot);
    const size_t rb = rank.at(b.robot);
    if (ra != rb) return ra < rb;
    return a.stamp_s < b.stamp_s;
  });
}

template <typename T>
void SortByRobotThenStamp(std::vector<T>& items) {
  SortByRobotThenStamp(items, RobotsInOrder(items));
}

}  // namespace tagfleet::io

#endif  // TAGFLEET_IO_ROBOT_ORDER_H_
