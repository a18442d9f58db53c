#ifndef TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_
#define TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_

#include <string>
#include <string_view>
#include <vector>

// The binding of a robot's data to its identity (docs/security.md, "Identity and robot id"):
// inquiries and odometry of robot R are written only in the partition RobotPartition(base, R),
// which a robot's DDS Security permissions grant for its own id alone, and readers take them
// from every robot's partition and check each sample against its writer's partitions.
namespace tagfleet::transport {

// `<base>/robot/<robot>` (topics.h, kRobotPartitionInfix); base may be empty.
std::string RobotPartition(std::string_view base, std::string_view robot);
// Matches RobotPartition(base, R) for every R: `<base>/robot/*`.
std::string RobotPartitionPattern(std::string_view base);
// True if a writer with these partitions speaks for `robot`: one of them is exactly
// RobotPartition(base, robot). A pattern never is (ids contain no '*').
bool WriterSpeaksFor(const std::vector<std::string>& writer_partitions, std::string_view base,
                     std::string_view robot);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_
