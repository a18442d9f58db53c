// A dataset whose names the wire cannot carry is refused when it is read, not deep inside a run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "common/identifier.h"
#include "io/dataset.h"
#include "io/dataset_test_util.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;

constexpr char kOdometry[] = "robot,t,x,y,theta\nr1,0,0,0,0\nr1,2,2,0,0\n";

StatusOr<Dataset> ReadWithAntenna(const testing::ScopedTempDir& dir, const std::string& antenna) {
  testing::WriteFile(dir.path() / "odometry.csv", kOdometry);
  testing::WriteFile(dir.path() / "rfid.jsonl", "{\"robot\":\"r1\",\"t\":1,\"reads\":{\"" +
                                                    antenna +
                                                    "\":{\"E20000000000000000000001\":2}}}\n");
  return ReadDataset(dir.path());
}

TEST(DatasetWireBoundsTest, AntennaNamesUpToTheWireBoundRead) {
  testing::ScopedTempDir dir;
  const std::string longest(kMaxAntennaNameLength, 'a');
  const StatusOr<Dataset> d = ReadWithAntenna(dir, longest);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->antenna_names, std::vector<std::string>{longest});
}

TEST(DatasetWireBoundsTest, AnAntennaNameLongerThanTheWireBoundIsRefusedWhenRead) {
  testing::ScopedTempDir dir;
  const StatusOr<Dataset> d = ReadWithAntenna(dir, std::string(kMaxAntennaNameLength + 1, 'a'));
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(d.status().message(), HasSubstr("rfid.jsonl"));
  EXPECT_THAT(d.status().message(), HasSubstr("is not an antenna name ([A-Za-z0-9_.-]{1,32}"));
}

TEST(DatasetWireBoundsTest, ARobotIdLongerThanTheWireBoundIsRefusedWhenRead) {
  testing::ScopedTempDir dir;
  const std::string robot(kMaxRobotIdLength + 1, 'r');
  testing::WriteFile(dir.path() / "odometry.csv",
                     "robot,t,x,y,theta\n" + robot + ",0,0,0,0\n" + robot + ",2,2,0,0\n");
  testing::WriteFile(dir.path() / "rfid.jsonl", "");
  const StatusOr<Dataset> d = ReadDataset(dir.path());
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.status().message(), HasSubstr("is not a robot id"));
}

}  // namespace
}  // namespace tagfleet::io
