#include "transport/robot_partition.h"

#include <algorithm>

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

}  // namespace tagfleet::transport
