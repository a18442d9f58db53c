// Values outside the documented ranges (value_ranges.h) and oversized input are refused with
// file, line, field and reason; snippets of bad bytes come back escaped.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/dataset.h"
#include "io/dataset_test_util.h"
#include "io/dataset_validation.h"
#include "io/rfid_jsonl.h"
#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ScopedTempDir;
using testing::WriteFile;

constexpr char kEpc[] = "E20000000000000000000001";

std::string Inquiry(const std::string& t) {
  return std::string("{\"robot\":\"r1\",\"t\":") + t + ",\"reads\":{\"left\":{\"" + kEpc +
         "\":3}}}\n";
}

class DatasetRangeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,1,0,0\nr1,2,2,0,0.1\n");
    Write("rfid.jsonl", Inquiry("0.5"));
  }
  void Write(const std::string& name, const std::string& content) {
    WriteFile(dir_.path() / name, content);
  }
  std::string At(const std::string& name, int line) const {
    return (dir_.path() / name).string() + ":" + std::to_string(line) + ":";
  }
  std::string Error() const {
    StatusOr<Dataset> d = ReadDataset(dir_.path());
    EXPECT_FALSE(d.ok()) << "expected the dataset to be rejected";
    if (d.ok()) return "";
    EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument) << d.status().message();
    return d.status().message();
  }

  ScopedTempDir dir_;
};

TEST_F(DatasetRangeTest, BaseDatasetIsValid) { EXPECT_TRUE(ReadDataset(dir_.path()).ok()); }

TEST_F(DatasetRangeTest, HugeOdometryCoordinate) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,1e308,0,0\nr1,2,2,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 3) + " field \"x\": 1e+308 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetRangeTest, CoordinateAtTheBoundIsAccepted) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,-1e6,0,0\nr1,1,1e6,1e6,-1e6\nr1,2,2,0,0\n");
  EXPECT_TRUE(ReadDataset(dir_.path()).ok());
}

TEST_F(DatasetRangeTest, HugeGroundTruthCoordinate) {
  Write("ground_truth.csv", "robot,t,x,y,theta\nr1,0,0,-2e6,0\n");
  EXPECT_EQ(Error(), At("ground_truth.csv", 2) + " field \"y\": -2e+06 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetRangeTest, HugeAngle) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,1e300\nr1,2,2,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) + " field \"theta\": 1e+300 is outside [-1e6, 1e6] rad");
}

TEST_F(DatasetRangeTest, HugeStampInRfid) {
  Write("rfid.jsonl", Inquiry("1e300"));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"t\": 1e+300 is outside [-1e12, 1e12] s");
}

TEST_F(DatasetRangeTest, HugeTagAndLayoutCoordinates) {
  Write("tags.csv", std::string("epc,x,y\n") + kEpc + ",1e300,0\n");
  EXPECT_EQ(Error(), At("tags.csv", 2) + " field \"x\": 1e+300 is outside [-1e6, 1e6] m");
  Write("tags.csv", std::string("epc,x,y\n") + kEpc + ",1,2\n");
  Write("layout.csv", "kind,x0,y0,x1,y1\nrack,0,0,1,5e6\n");
  EXPECT_EQ(Error(), At("layout.csv", 2) + " field \"y1\": 5e+06 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetRangeTest, WriterRefusesWhatTheReaderRefuses) {
  StatusOr<Dataset> d = ReadDataset(dir_.path());
  ASSERT_TRUE(d.ok()) << d.status().message();
  d->odometry[1].pose.x_m = 1e308;
  const Status status = ValidateDataset(*d);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(),
              HasSubstr("odometry.csv: robot \"r1\" at t 1: x 1e+308 is outside"));
}

TEST_F(DatasetRangeTest, OverlongCsvLineIsRefusedBeforeSplitting) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0" + std::string(kMaxLineBytes, ',') + "\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) +
                         " line is 1048586 bytes long, more than the limit of " + "1048576 bytes");
}

TEST_F(DatasetRangeTest, OverlongJsonLineIsRefusedBeforeParsing) {
  Write("rfid.jsonl", std::string(2 * kMaxLineBytes, '['));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) +
                         " line is 2097152 bytes long, more than the limit of 1048576 bytes");
}

TEST_F(DatasetRangeTest, DeeplyNestedJsonIsRefusedWhileParsing) {
  Write("rfid.jsonl", std::string(100000, '['));
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 1) + " JSON nested deeper than 8 levels (an inquiry needs 3)");
  std::string objects;
  for (int i = 0; i < 50000; ++i) objects += "{\"a\":";
  Write("rfid.jsonl", objects);
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 1) + " JSON nested deeper than 8 levels (an inquiry needs 3)");
}

TEST_F(DatasetRangeTest, BadBytesInMessagesAreEscaped) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"t\":\x1b[2J\x9b\xff}\n");
  const std::string error = Error();
  EXPECT_THAT(error, HasSubstr(At("rfid.jsonl", 1) + " invalid JSON: "));
  EXPECT_THAT(error, Not(HasSubstr("\x1b")));
  EXPECT_THAT(error, Not(HasSubstr("\x9b")));
  // JSON's own escape puts the control byte into the robot id.
  Write("rfid.jsonl", "{\"robot\":\"r\\u001b[31m\",\"t\":1,\"reads\":{\"left\":{}}}\n");
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 1) +
                " field \"robot\": \"r\\x1b[31m\" is not a robot id ([A-Za-z0-9_.-]{1,64})");
}

}  // namespace
}  // namespace tagfleet::io
