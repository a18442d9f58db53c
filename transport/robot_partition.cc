#include "transport/robot_partition.h"

#include <algorithm>

#include "common/identifier.h"
#include "transport/topics.h"

namespace tagfleet::transport {

std::string RobotPartition(std::string_view base, std::string_view robot) {
  std::string out(base);
  out += kRobotPartitionInfix;
  out += robot;
  return out;
}

std::string RobotPartitionPattern(std::string_view base) { return RobotPartition(base, "*"); }

bool WriterSpeaksFor(const std::vector<std::string>& writer_partitions, std::string_view base,
                     std::string_view robot) {
  const std::string own = RobotPartition(base, robot);
  return std::find(writer_partitions.begin(), writer_partitions.end(), own) !=
         writer_partitions.end();
}

std::string AgentNodeName(std::string_view robot) {
  std::string name = "agent-";
  name += robot;
  return name.size() <= kMaxNodeIdLength ? name : std::string(robot);
}

bool WriterMayPublishHeartbeat(const std::vector<std::string>& writer_partitions,
                               std::string_view base, std::string_view node, bool agent) {
  const std::string prefix = RobotPartition(base, "");
  bool in_robot_partition = false;
  for (const std::string& p : writer_partitions) {
    if (p.compare(0, prefix.size(), prefix) != 0) continue;
    in_robot_partition = true;
    const std::string_view robot = std::string_view(p).substr(prefix.size());
    if (agent && !robot.empty() && AgentNodeName(robot) == node) return true;
  }
  return !agent && !in_robot_partition;
}

}  // namespace tagfleet::transport
