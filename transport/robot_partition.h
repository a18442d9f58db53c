#ifndef TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_
#define TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_

#include <string>
#include <string_view>
#include <vector>

// The binding of a robot's data to its identity (docs/security.md, "Identity and robot id"):
// inquiries, odometry and the agent's heartbeats of robot R are written only in the partition
// RobotPartition(base, R), which a robot's DDS Security permissions grant for its own id alone,
// and readers take them from every robot's partition and check each sample against its
// writer's partitions.
namespace tagfleet::transport {

// `<base>/robot/<robot>` (topics.h, kRobotPartitionInfix); base may be empty.
std::string RobotPartition(std::string_view base, std::string_view robot);
// Matches RobotPartition(base, R) for every R: `<base>/robot/*`.
std::string RobotPartitionPattern(std::string_view base);
// True if a writer with these partitions speaks for `robot`: one of them is exactly
// RobotPartition(base, robot). A pattern never is (ids contain no '*').
bool WriterSpeaksFor(const std::vector<std::string>& writer_partitions, std::string_view base,
                     std::string_view robot);

// The status node name of the agent of `robot`: `agent-<robot>`, or the robot id itself when
// that would be longer than a node id may be.
std::string AgentNodeName(std::string_view robot);

// True if a writer with these partitions may publish the heartbeat of `node`: an agent's
// (`agent`) only from RobotPartition(base, R) of the robot R whose AgentNodeName is `node`, any
// other node's only from outside every robot partition under `base` (a service or tool does not
// speak from a robot's partition).
bool WriterMayPublishHeartbeat(const std::vector<std::string>& writer_partitions,
                               std::string_view base, std::string_view node, bool agent);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_ROBOT_PARTITION_H_
