// Every kind of bad input is rejected with a message that names file, line and field.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/dataset.h"
#include "io/dataset_test_util.h"
#include "io/dataset_validation.h"
#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ScopedTempDir;
using testing::WriteFile;

constexpr char kEpc1[] = "E20000000000000000000001";
constexpr char kEpc2[] = "E20000000000000000000002";

const std::string kOdometry =
    "robot,t,x,y,theta\n"
    "r1,0,0,0,0\n"
    "r1,1,1,0,0\n"
    "r1,2,2,0,0.1\n"
    "r2,0,5,5,1\n"
    "r2,2,6,5,1\n";

std::string Inquiry(const std::string& robot, const std::string& t, const std::string& left,
                    const std::string& right) {
  return "{\"robot\":\"" + robot + "\",\"t\":" + t + ",\"reads\":{\"left\":{" + left +
         "},\"right\":{" + right + "}}}\n";
}

const std::string kRfid = Inquiry("r1", "0.5", "\"" + std::string(kEpc1) + "\":3", "") +
                          Inquiry("r2", "1", "", "\"" + std::string(kEpc2) + "\":1");

class DatasetErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Write("odometry.csv", kOdometry);
    Write("rfid.jsonl", kRfid);
    Write("ground_truth.csv", kOdometry);
    Write("tags.csv", std::string("epc,x,y\n") + kEpc1 + ",1,2\n" + kEpc2 + ",3,4\n");
    Write("layout.csv", "kind,x0,y0,x1,y1\nrack,0,0,1,5\n");
  }

  void Write(const std::string& name, const std::string& content) {
    WriteFile(dir_.path() / name, content);
  }
  // "<dir>/<name>:<line>:" as error messages start.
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

TEST_F(DatasetErrorTest, BaseDatasetIsValid) {
  StatusOr<Dataset> d = ReadDataset(dir_.path());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->inquiries.size(), 2u);
}

TEST_F(DatasetErrorTest, NonNumericOdometryValue) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,abc,0,0\nr2,0,0,0,0\nr2,2,0,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 3) + " field \"x\": \"abc\" is not a number");
}

TEST_F(DatasetErrorTest, NonFiniteOdometryValue) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,nan\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) + " field \"theta\": \"nan\" is not finite");
}

TEST_F(DatasetErrorTest, InfiniteGroundTruthValue) {
  Write("ground_truth.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,-inf,0,0\n");
  EXPECT_EQ(Error(), At("ground_truth.csv", 3) + " field \"x\": \"-inf\" is not finite");
}

TEST_F(DatasetErrorTest, OutOfRangeValue) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,1e999,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 2) + " field \"x\": \"1e999\" is out of"));
}

TEST_F(DatasetErrorTest, EmptyValue) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) + " field \"x\": value is empty");
}

TEST_F(DatasetErrorTest, MissingColumn) {
  Write("odometry.csv", "robot,t,x,y\nr1,0,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 1) + " field \"theta\": missing column in the header row");
}

TEST_F(DatasetErrorTest, MissingHeaderRow) {
  Write("odometry.csv", "");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 1) + " missing header row"));
}

TEST_F(DatasetErrorTest, HeaderlessFileReportsMissingColumn) {
  Write("odometry.csv", "r1,0,0,0,0\nr1,1,0,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 1) + " field \"robot\": missing column"));
}

TEST_F(DatasetErrorTest, MissingValueInShortRow) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 3) + " field \"theta\": missing value"));
}

TEST_F(DatasetErrorTest, TimeGoingBackwardsInOdometry) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr2,0,0,0,0\nr1,2,0,0,0\nr1,1.5,0,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 5) +
                         " field \"t\": 1.5 is before the previous stamp 2 of robot \"r1\" "
                         "(line 4); time must strictly increase per robot");
}

TEST_F(DatasetErrorTest, RepeatedStampInOdometry) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,0,1,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 3) + " field \"t\": 0 repeats the previous"));
}

TEST_F(DatasetErrorTest, TimeGoingBackwardsInGroundTruth) {
  Write("ground_truth.csv", "robot,t,x,y,theta\nr1,1,0,0,0\nr1,0.5,0,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("ground_truth.csv", 3) + " field \"t\": 0.5 is before"));
}

TEST_F(DatasetErrorTest, TimeGoingBackwardsInRfid) {
  Write("rfid.jsonl",
        Inquiry("r1", "1.5", "", "") + Inquiry("r2", "1", "", "") + Inquiry("r1", "1.25", "", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 3) +
                                 " field \"t\": 1.25 is before the previous stamp 1.5 of robot "
                                 "\"r1\" (line 1)"));
}

TEST_F(DatasetErrorTest, RepeatedStampInRfid) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "") + Inquiry("r1", "1", "", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 2) + " field \"t\": 1 repeats"));
}

TEST_F(DatasetErrorTest, NegativeCount) {
  Write("rfid.jsonl",
        Inquiry("r1", "1", "", "") + Inquiry("r1", "1.5", "\"" + std::string(kEpc1) + "\":-3", ""));
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 2) + " field \"reads.left." + kEpc1 + "\": count -3 is negative");
}

TEST_F(DatasetErrorTest, NonIntegerCount) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "\"" + std::string(kEpc1) + "\":2.5"));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"reads.right." + kEpc1 +
                         "\": count 2.5 is not an integer");
}

TEST_F(DatasetErrorTest, CountTooLarge) {
  Write("rfid.jsonl", Inquiry("r1", "1", "\"" + std::string(kEpc1) + "\":4294967296", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads.left." + kEpc1 +
                                 "\": count 4294967296 is too large"));
}

TEST_F(DatasetErrorTest, CountIsAString) {
  Write("rfid.jsonl", Inquiry("r1", "1", "\"" + std::string(kEpc1) + "\":\"3\"", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads.left." + kEpc1 +
                                 "\": count must be a non-negative integer, got string"));
}

TEST_F(DatasetErrorTest, MalformedEpcInRfid) {
  Write("rfid.jsonl", Inquiry("r1", "1", "\"E2000000000000000000000G\":1", ""));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) +
                         " field \"reads.left.E2000000000000000000000G\": "
                         "\"E2000000000000000000000G\" is not an EPC-96 (24 hex digits)");
}

TEST_F(DatasetErrorTest, ShortEpcInRfid) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "\"E200\":1"));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads.right.E200\": \"E200\" is "
                                                       "not an EPC-96"));
}

TEST_F(DatasetErrorTest, MalformedEpcInTags) {
  Write("tags.csv", "epc,x,y\nnot-an-epc,1,2\n");
  EXPECT_EQ(Error(),
            At("tags.csv", 2) + " field \"epc\": \"not-an-epc\" is not an EPC-96 (24 hex digits)");
}

TEST_F(DatasetErrorTest, SameEpcTwiceInOneAntennaDifferentCase) {
  std::string lower = kEpc1;
  lower[0] = 'e';
  Write("rfid.jsonl",
        Inquiry("r1", "1", "\"" + std::string(kEpc1) + "\":1,\"" + lower + "\":2", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads.left." + lower +
                                 "\": same EPC as \"" + kEpc1 + "\""));
}

TEST_F(DatasetErrorTest, DuplicateJsonKey) {
  Write("rfid.jsonl",
        Inquiry("r1", "1", "\"" + std::string(kEpc1) + "\":1,\"" + kEpc1 + "\":2", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " key \"" + kEpc1 + "\" appears twice"));
}

TEST_F(DatasetErrorTest, DuplicateTagInTagsCsv) {
  Write("tags.csv", std::string("epc,x,y\n") + kEpc1 + ",1,2\n" + "e20000000000000000000001,3,4\n");
  EXPECT_THAT(Error(), HasSubstr(At("tags.csv", 3) + " field \"epc\": EPC " + kEpc1 +
                                 " already listed on line 2"));
}

TEST_F(DatasetErrorTest, InquiryOfRobotWithoutOdometry) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "") + Inquiry("r9", "1", "", ""));
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 2) + " field \"robot\": robot \"r9\" has no odometry in odometry.csv");
}

TEST_F(DatasetErrorTest, InquiryOutsideOdometrySpan) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "") + Inquiry("r1", "2.5", "", ""));
  EXPECT_EQ(Error(), At("rfid.jsonl", 2) +
                         " field \"t\": 2.5 is outside the odometry of robot \"r1\" (t from 0 to "
                         "2 in odometry.csv)");
}

TEST_F(DatasetErrorTest, InquiryBeforeOdometrySpan) {
  Write("rfid.jsonl", Inquiry("r2", "-0.5", "", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"t\": -0.5 is outside"));
}

TEST_F(DatasetErrorTest, GroundTruthOfRobotWithoutOdometry) {
  Write("ground_truth.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr7,0,0,0,0\n");
  EXPECT_EQ(Error(), At("ground_truth.csv", 3) +
                         " field \"robot\": robot \"r7\" has no odometry in odometry.csv");
}

TEST_F(DatasetErrorTest, AntennaSetMismatch) {
  Write("rfid.jsonl",
        Inquiry("r1", "1", "", "") + "{\"robot\":\"r2\",\"t\":1,\"reads\":{\"left\":{}}}\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 2) +
                         " field \"reads\": antennas {left} differ from {left,right} of the first "
                         "inquiry (line 1); all robots of a dataset share one antenna set");
}

TEST_F(DatasetErrorTest, NoAntennaAtAll) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"t\":1,\"reads\":{}}\n");
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads\": no antenna"));
}

TEST_F(DatasetErrorTest, BadAntennaName) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"t\":1,\"reads\":{\"left antenna\":{}}}\n");
  EXPECT_THAT(Error(),
              HasSubstr(At("rfid.jsonl", 1) + " field \"reads\": \"left antenna\" is not an "
                                              "antenna name"));
}

TEST_F(DatasetErrorTest, AntennaNotAnObject) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"t\":1,\"reads\":{\"left\":[],\"right\":{}}}\n");
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"reads.left\": expected an "
                                                       "object of EPC counts, got array"));
}

TEST_F(DatasetErrorTest, MissingRobotKey) {
  Write("rfid.jsonl", "{\"t\":1,\"reads\":{\"left\":{},\"right\":{}}}\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"robot\": missing");
}

TEST_F(DatasetErrorTest, MissingStampKey) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"reads\":{\"left\":{},\"right\":{}}}\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"t\": missing");
}

TEST_F(DatasetErrorTest, StampIsAString) {
  Write("rfid.jsonl", "{\"robot\":\"r1\",\"t\":\"1\",\"reads\":{\"left\":{},\"right\":{}}}\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"t\": expected a number, got string");
}

TEST_F(DatasetErrorTest, StampOverflow) {
  Write("rfid.jsonl", Inquiry("r1", "1e400", "", ""));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " invalid JSON: number overflow parsing '1e400'");
}

TEST_F(DatasetErrorTest, MissingReadsKey) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "") + "{\"robot\":\"r1\",\"t\":1.5}\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 2) + " field \"reads\": missing");
}

TEST_F(DatasetErrorTest, InvalidJson) {
  Write("rfid.jsonl", Inquiry("r1", "1", "", "") + "{\"robot\":\"r1\",\"t\":1.5,\n");
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 2) + " invalid JSON: "));
}

TEST_F(DatasetErrorTest, JsonArrayInsteadOfObject) {
  Write("rfid.jsonl", "[1,2,3]\n");
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " expected a JSON object, got array");
}

TEST_F(DatasetErrorTest, InvalidRobotIdInOdometry) {
  Write("odometry.csv", "robot,t,x,y,theta\nrobot one,0,0,0,0\n");
  EXPECT_THAT(Error(), HasSubstr(At("odometry.csv", 2) +
                                 " field \"robot\": \"robot one\" is not a robot id"));
}

TEST_F(DatasetErrorTest, TooLongRobotIdInRfid) {
  Write("rfid.jsonl", Inquiry(std::string(65, 'r'), "1", "", ""));
  EXPECT_THAT(Error(), HasSubstr(At("rfid.jsonl", 1) + " field \"robot\": \"rrrr"));
  EXPECT_THAT(Error(), HasSubstr("is not a robot id"));
}

TEST_F(DatasetErrorTest, BadLayoutKindAndValue) {
  Write("layout.csv", "kind,x0,y0,x1,y1\n,0,0,1,1\n");
  EXPECT_THAT(Error(), HasSubstr(At("layout.csv", 2) + " field \"kind\": \"\" is not a layout"));
  Write("layout.csv", "kind,x0,y0,x1,y1\nrack,0,0,1,one\n");
  EXPECT_EQ(Error(), At("layout.csv", 2) + " field \"y1\": \"one\" is not a number");
}

TEST_F(DatasetErrorTest, UnterminatedQuote) {
  Write("tags.csv", "epc,x,y\n\"E20000000000000000000001,1,2\n");
  EXPECT_THAT(Error(), HasSubstr(At("tags.csv", 2) + " field 1: unterminated quote"));
}

// Values outside the documented ranges (value_ranges.h) and oversized input; snippets of bad
// bytes come back escaped.

TEST_F(DatasetErrorTest, HugeOdometryCoordinate) {
  Write("odometry.csv",
        "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,1e308,0,0\nr1,2,2,0,0\nr2,0,0,0,0\nr2,2,0,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 3) + " field \"x\": 1e+308 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetErrorTest, CoordinateAtTheBoundIsAccepted) {
  Write("odometry.csv",
        "robot,t,x,y,theta\nr1,0,-1e6,0,0\nr1,1,1e6,1e6,-1e6\nr1,2,2,0,0\nr2,0,0,0,0\nr2,2,0,0,"
        "1e6\n");
  EXPECT_TRUE(ReadDataset(dir_.path()).ok());
}

TEST_F(DatasetErrorTest, HugeGroundTruthCoordinate) {
  Write("ground_truth.csv", "robot,t,x,y,theta\nr1,0,0,-2e6,0\n");
  EXPECT_EQ(Error(), At("ground_truth.csv", 2) + " field \"y\": -2e+06 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetErrorTest, HugeAngle) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,1e300\nr1,2,2,0,0\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) + " field \"theta\": 1e+300 is outside [-1e6, 1e6] rad");
}

TEST_F(DatasetErrorTest, HugeStampInRfid) {
  Write("rfid.jsonl", Inquiry("r1", "1e300", "", ""));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) + " field \"t\": 1e+300 is outside [-1e12, 1e12] s");
}

TEST_F(DatasetErrorTest, HugeTagAndLayoutCoordinates) {
  Write("tags.csv", std::string("epc,x,y\n") + kEpc1 + ",1e300,0\n");
  EXPECT_EQ(Error(), At("tags.csv", 2) + " field \"x\": 1e+300 is outside [-1e6, 1e6] m");
  Write("tags.csv", std::string("epc,x,y\n") + kEpc1 + ",1,2\n");
  Write("layout.csv", "kind,x0,y0,x1,y1\nrack,0,0,1,5e6\n");
  EXPECT_EQ(Error(), At("layout.csv", 2) + " field \"y1\": 5e+06 is outside [-1e6, 1e6] m");
}

TEST_F(DatasetErrorTest, WriterRefusesWhatTheReaderRefuses) {
  StatusOr<Dataset> d = ReadDataset(dir_.path());
  ASSERT_TRUE(d.ok()) << d.status().message();
  d->odometry[1].pose.x_m = 1e308;  // r1 at t 1
  const Status status = ValidateDataset(*d);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(),
              HasSubstr("odometry.csv: robot \"r1\" at t 1: x 1e+308 is outside"));
}

TEST_F(DatasetErrorTest, OverlongCsvLineIsRefusedBeforeSplitting) {
  Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0" + std::string(kMaxLineBytes, ',') + "\n");
  EXPECT_EQ(Error(), At("odometry.csv", 2) +
                         " line is 1048586 bytes long, more than the limit of " + "1048576 bytes");
}

TEST_F(DatasetErrorTest, OverlongJsonLineIsRefusedBeforeParsing) {
  Write("rfid.jsonl", std::string(2 * kMaxLineBytes, '['));
  EXPECT_EQ(Error(), At("rfid.jsonl", 1) +
                         " line is 2097152 bytes long, more than the limit of 1048576 bytes");
}

TEST_F(DatasetErrorTest, DeeplyNestedJsonIsRefusedWhileParsing) {
  Write("rfid.jsonl", std::string(100000, '['));
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 1) + " JSON nested deeper than 8 levels (an inquiry needs 3)");
  std::string objects;
  for (int i = 0; i < 50000; ++i) objects += "{\"a\":";
  Write("rfid.jsonl", objects);
  EXPECT_EQ(Error(),
            At("rfid.jsonl", 1) + " JSON nested deeper than 8 levels (an inquiry needs 3)");
}

TEST_F(DatasetErrorTest, BadBytesInMessagesAreEscaped) {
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

TEST(DatasetFilesTest, MissingRequiredFilesAndFolder) {
  ScopedTempDir dir;
  StatusOr<Dataset> none = ReadDataset(dir.path() / "nope");
  EXPECT_EQ(none.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(none.status().message(), HasSubstr("nope does not exist"));

  StatusOr<Dataset> no_odometry = ReadDataset(dir.path());
  EXPECT_EQ(no_odometry.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(no_odometry.status().message(), HasSubstr("odometry.csv: no such file"));

  WriteFile(dir.path() / "odometry.csv", kOdometry);
  StatusOr<Dataset> no_rfid = ReadDataset(dir.path());
  EXPECT_EQ(no_rfid.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(no_rfid.status().message(), HasSubstr("rfid.jsonl: no such file"));

  WriteFile(dir.path() / "plain_file", "x");
  EXPECT_EQ(ReadDataset(dir.path() / "plain_file").status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace tagfleet::io
