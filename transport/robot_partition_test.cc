#include "transport/robot_partition.h"

#include <gtest/gtest.h>

namespace tagfleet::transport {
namespace {

TEST(RobotPartitionTest, NamesTheRobotAfterTheBase) {
  EXPECT_EQ(RobotPartition("site-a", "r1"), "site-a/robot/r1");
  EXPECT_EQ(RobotPartition("", "r1"), "/robot/r1");
  EXPECT_EQ(RobotPartitionPattern("site-a"), "site-a/robot/*");
  EXPECT_EQ(RobotPartitionPattern(""), "/robot/*");
}

TEST(RobotPartitionTest, AWriterSpeaksOnlyForTheRobotOfItsOwnPartition) {
  EXPECT_TRUE(WriterSpeaksFor({"s/robot/r1"}, "s", "r1"));
  EXPECT_FALSE(WriterSpeaksFor({"s/robot/r1"}, "s", "r2"));
  // Another base, the base itself, a pattern, or no partition at all: nobody.
  EXPECT_FALSE(WriterSpeaksFor({"t/robot/r1"}, "s", "r1"));
  EXPECT_FALSE(WriterSpeaksFor({"s"}, "s", "r1"));
  EXPECT_FALSE(WriterSpeaksFor({"s/robot/*"}, "s", "r1"));
  EXPECT_FALSE(WriterSpeaksFor({}, "s", "r1"));
  // Ids may contain '.', so a suffix match would let "r1" speak for "x.r1"; equality does not.
  EXPECT_FALSE(WriterSpeaksFor({"s/robot/r1"}, "s", "x.r1"));
  EXPECT_FALSE(WriterSpeaksFor({"s/robot/x.r1"}, "s", "r1"));
  // Several partitions: any one of them binds.
  EXPECT_TRUE(WriterSpeaksFor({"s", "s/robot/r2"}, "s", "r2"));
}

TEST(RobotPartitionTest, AnAgentsNodeNameIsDerivedFromItsRobot) {
  EXPECT_EQ(AgentNodeName("r1"), "agent-r1");
  const std::string longest(58, 'a');  // "agent-" + 58 = 64, the longest node id
  EXPECT_EQ(AgentNodeName(longest), "agent-" + longest);
  const std::string longer(59, 'a');
  EXPECT_EQ(AgentNodeName(longer), longer);
}

TEST(RobotPartitionTest, AnAgentsHeartbeatOnlyFromItsRobotsPartition) {
  EXPECT_TRUE(WriterMayPublishHeartbeat({"s/robot/r1"}, "s", "agent-r1", true));
  // r1 writing the heartbeat of r2's agent, or under the robot id instead of the node name.
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/r1"}, "s", "agent-r2", true));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/r1"}, "s", "r1", true));
  // Outside every robot partition, in another base, from a pattern or no partition: nobody's.
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s"}, "s", "agent-r1", true));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"t/robot/r1"}, "s", "agent-r1", true));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/*"}, "s", "agent-r1", true));
  EXPECT_FALSE(WriterMayPublishHeartbeat({}, "", "agent-r1", true));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/"}, "s", "agent-", true));
  // The default partition (empty base): Cyclone reports no partition for a writer in it.
  EXPECT_TRUE(WriterMayPublishHeartbeat({"/robot/r1"}, "", "agent-r1", true));
  // A robot id too long for the prefix is the node name itself.
  const std::string longer(59, 'a');
  EXPECT_TRUE(WriterMayPublishHeartbeat({"s/robot/" + longer}, "s", longer, true));
}

TEST(RobotPartitionTest, AServicesHeartbeatNeverFromARobotsPartition) {
  EXPECT_TRUE(WriterMayPublishHeartbeat({"s"}, "s", "mapper", false));
  EXPECT_TRUE(WriterMayPublishHeartbeat({}, "", "mapper", false));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/r1"}, "s", "mapper", false));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"/robot/r1"}, "", "mapper", false));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/*"}, "s", "mapper", false));
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s", "s/robot/r1"}, "s", "mapper", false));
  // Not even under the name of the agent of the robot whose partition it is.
  EXPECT_FALSE(WriterMayPublishHeartbeat({"s/robot/r1"}, "s", "agent-r1", false));
}

}  // namespace
}  // namespace tagfleet::transport
