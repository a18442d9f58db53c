#include "io/dataset_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/dataset_test_util.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;

Dataset Valid() {
  Dataset d;
  d.antenna_names = {"left", "right"};
  d.tags.Intern(*slam::Epc::Parse("E20000000000000000000001"));
  d.odometry = {{"r1", 0.0, {}}, {"r1", 2.0, {}}};
  d.inquiries.push_back({"r1", 1.0, slam::Fingerprint{{{{0, 1}}, {}}}});
  d.ground_truth = {{"r1", 0.0, {}}};
  d.tag_truth = {{d.tags.epc(0), 1.0, 2.0}};
  d.layout = {{"rack", 0, 0, 1, 1}};
  return d;
}

std::string Problem(const Dataset& d) { return ValidateDataset(d).message(); }

TEST(ValidateDatasetTest, AcceptsValidDataset) { EXPECT_TRUE(ValidateDataset(Valid()).ok()); }

TEST(ValidateDatasetTest, RejectsWhatTheReaderWouldReject) {
  Dataset d = Valid();
  d.odometry[1].pose.x_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(Problem(d), HasSubstr("odometry.csv: robot \"r1\" at t 2: x is not finite"));

  d = Valid();
  d.odometry[1].stamp_s = 0.0;
  EXPECT_THAT(Problem(d), HasSubstr("stamp appears twice"));

  d = Valid();
  d.odometry[0].robot = "r 1";
  EXPECT_THAT(Problem(d), HasSubstr("is not a robot id"));

  d = Valid();
  d.inquiries[0].robot = "r2";
  EXPECT_THAT(Problem(d), HasSubstr("rfid.jsonl: robot \"r2\" at t 1: robot has no odometry"));

  d = Valid();
  d.inquiries[0].stamp_s = 3.0;
  EXPECT_THAT(Problem(d), HasSubstr("outside the robot's odometry (t from 0 to 2)"));

  d = Valid();
  d.inquiries[0].fingerprint.antennas.pop_back();
  EXPECT_THAT(Problem(d), HasSubstr("fingerprint has 1 antenna lists but the dataset has 2"));

  d = Valid();
  d.inquiries[0].fingerprint.antennas[0][0].tag = 7;
  EXPECT_THAT(Problem(d), HasSubstr("tag index 7 is not in the tag dictionary"));

  d = Valid();
  d.antenna_names[1] = "left";
  EXPECT_THAT(Problem(d), HasSubstr("antenna \"left\" listed twice"));

  d = Valid();
  d.ground_truth[0].robot = "r9";
  EXPECT_THAT(Problem(d),
              HasSubstr("ground_truth.csv: robot \"r9\" at t 0: robot has no odometry"));

  d = Valid();
  d.tag_truth.push_back(d.tag_truth[0]);
  EXPECT_THAT(Problem(d), HasSubstr("tags.csv: EPC E20000000000000000000001: listed twice"));

  d = Valid();
  d.layout[0].kind = "";
  EXPECT_THAT(Problem(d), HasSubstr("layout.csv: rectangle 0"));
}

TEST(ValidateDatasetTest, WriterRefusesInvalidDatasetAndWritesNothing) {
  testing::ScopedTempDir dir;
  Dataset d = Valid();
  d.inquiries[0].stamp_s = std::numeric_limits<double>::infinity();
  const Status status = WriteDataset(d, dir.path() / "out");
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("dataset not written: rfid.jsonl"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace tagfleet::io
