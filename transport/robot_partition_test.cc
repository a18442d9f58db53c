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

}  // namespace
}  // namespace tagfleet::transport
