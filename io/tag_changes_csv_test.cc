// tag_changes.csv: reading, its errors (file:line:field), writing and the round trip.

#include "io/tag_changes_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/dataset.h"
#include "io/dataset_compare.h"
#include "io/dataset_test_util.h"
#include "io/dataset_validation.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::ScopedTempDir;
using testing::WriteFile;

constexpr char kEpc1[] = "E20000000000000000000001";
constexpr char kEpc2[] = "E20000000000000000000002";
constexpr char kEpc3[] = "E20000000000000000000003";
constexpr char kHeader[] = "stamp_s,epc,change,x_m,y_m\n";

slam::Epc Epc(const char* text) { return *slam::Epc::Parse(text); }

class TagChangesFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Write("odometry.csv", "robot,t,x,y,theta\nr1,0,0,0,0\nr1,10,1,0,0\n");
    Write("rfid.jsonl", std::string("{\"robot\":\"r1\",\"t\":5,\"reads\":{\"left\":{\"") + kEpc3 +
                            "\":2,\"" + kEpc1 + "\":1},\"right\":{}}}\n");
    Write("tags.csv", std::string("epc,x,y\n") + kEpc1 + ",1,2\n" + kEpc2 + ",3,4\n");
  }
  void Write(const std::string& name, const std::string& content) {
    WriteFile(dir_.path() / name, content);
  }
  std::string At(int line) const {
    return (dir_.path() / kTagChangesFile).string() + ":" + std::to_string(line) + ":";
  }
  std::string ErrorWith(const std::string& rows) {
    Write(kTagChangesFile, kHeader + rows);
    StatusOr<Dataset> d = ReadDataset(dir_.path());
    EXPECT_FALSE(d.ok()) << "expected the dataset to be rejected";
    if (d.ok()) return "";
    EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument) << d.status().message();
    return d.status().message();
  }

  ScopedTempDir dir_;
};

TEST_F(TagChangesFileTest, ReadsEveryKindAndInternsAppearedTagsAfterTagsCsv) {
  Write(kTagChangesFile, std::string(kHeader) + "1.5," + kEpc1 + ",moved,7,8\n" + "2," + kEpc3 +
                             ",appeared,9,1\n" + "2," + kEpc2 + ",missing,3,4\n" + "3.25," + kEpc1 +
                             ",moved,7.5,8\n");
  StatusOr<Dataset> d = ReadDataset(dir_.path());
  ASSERT_TRUE(d.ok()) << d.status().message();
  const std::vector<TagChangeTruth> expected = {
      {1.5, Epc(kEpc1), slam::TagChangeKind::kMoved, 7.0, 8.0},
      {2.0, Epc(kEpc3), slam::TagChangeKind::kAppeared, 9.0, 1.0},
      {2.0, Epc(kEpc2), slam::TagChangeKind::kMissing, 3.0, 4.0},
      {3.25, Epc(kEpc1), slam::TagChangeKind::kMoved, 7.5, 8.0}};
  EXPECT_EQ(d->tag_changes, expected);
  ASSERT_EQ(d->tags.size(), 3u);
  EXPECT_EQ(d->tags.epc(0), Epc(kEpc1));  // tags.csv first: index i is tag_truth[i] ...
  EXPECT_EQ(d->tags.epc(1), Epc(kEpc2));
  EXPECT_EQ(d->tags.epc(2), Epc(kEpc3));  // ... then the appeared tag, before rfid.jsonl's.
}

TEST_F(TagChangesFileTest, UnknownChangeName) {
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc1 + ",stolen,0,0\n"),
            At(2) + " field \"change\": \"stolen\" is not moved, appeared or missing");
}

TEST_F(TagChangesFileTest, NonFiniteNumber) {
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc1 + ",moved,nan,0\n"),
            At(2) + " field \"x_m\": \"nan\" is not finite");
  EXPECT_EQ(ErrorWith(std::string("inf,") + kEpc1 + ",moved,0,0\n"),
            At(2) + " field \"stamp_s\": \"inf\" is not finite");
}

TEST_F(TagChangesFileTest, BadEpc) {
  EXPECT_EQ(ErrorWith("1,E2000,moved,0,0\n"),
            At(2) + " field \"epc\": \"E2000\" is not an EPC-96 (24 hex digits)");
}

TEST_F(TagChangesFileTest, TimeGoingBackwards) {
  EXPECT_EQ(ErrorWith(std::string("5,") + kEpc1 + ",moved,0,0\n4," + kEpc2 + ",moved,0,0\n"),
            At(3) +
                " field \"stamp_s\": 4 is before the previous change at 5; changes must be "
                "in time order");
}

TEST_F(TagChangesFileTest, MovedBeforeItExists) {
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc3 + ",moved,0,0\n"),
            At(2) + " field \"epc\": EPC " + kEpc3 +
                " moved before it exists (not in tags.csv and not appeared before)");
}

TEST_F(TagChangesFileTest, MissingOrMovedAfterItIsGone) {
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc1 + ",missing,1,2\n2," + kEpc1 + ",moved,0,0\n"),
            At(3) + " field \"epc\": EPC " + kEpc1 + " moved after it went missing at 1");
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc1 + ",missing,1,2\n2," + kEpc1 + ",missing,1,2\n"),
            At(3) + " field \"epc\": EPC " + kEpc1 + " missing after it went missing at 1");
}

TEST_F(TagChangesFileTest, AppearedWhilePresent) {
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc2 + ",appeared,0,0\n"),
            At(2) + " field \"epc\": EPC " + kEpc2 + " appeared while it is present (listed in " +
                kTagsFile + ")");
  EXPECT_EQ(ErrorWith(std::string("1,") + kEpc3 + ",appeared,0,0\n2," + kEpc3 + ",appeared,0,0\n"),
            At(3) + " field \"epc\": EPC " + kEpc3 + " appeared while it is present (since 1)");
}

TEST_F(TagChangesFileTest, ReappearingAfterMissingIsFine) {
  Write(kTagChangesFile, std::string(kHeader) + "1," + kEpc1 + ",missing,1,2\n2," + kEpc1 +
                             ",appeared,5,5\n3," + kEpc1 + ",moved,6,6\n");
  StatusOr<Dataset> d = ReadDataset(dir_.path());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->tag_changes.size(), 3u);
}

TEST_F(TagChangesFileTest, WithoutTagsCsvOnlyAppearancesCanComeFirst) {
  std::filesystem::remove(dir_.path() / kTagsFile);
  EXPECT_THAT(ErrorWith(std::string("1,") + kEpc1 + ",missing,1,2\n"),
              HasSubstr("missing before it exists"));
}

Dataset SmallDatasetWithChanges() {
  Dataset d;
  d.antenna_names = {"left", "right"};
  d.odometry = {{"r1", 0.0, {}}, {"r1", 10.0, {}}};
  d.tag_truth = {{Epc(kEpc1), 1.0, 2.0}, {Epc(kEpc2), 3.0, 4.0}};
  for (const auto& t : d.tag_truth) d.tags.Intern(t.epc);
  d.tag_changes = {{0.1 + 0.2, Epc(kEpc1), slam::TagChangeKind::kMoved, 1.0 / 3.0, -2e-9},
                   {0.3 + 1e-12, Epc(kEpc3), slam::TagChangeKind::kAppeared, 5.0, 6.0},
                   {7.0, Epc(kEpc2), slam::TagChangeKind::kMissing, 3.0, 4.0}};
  d.tags.Intern(Epc(kEpc3));
  d.inquiries.push_back({"r1", 5.0, slam::Fingerprint{{{{2, 3}}, {}}}});
  return d;
}

TEST(TagChangesRoundTripTest, WriteThenReadIsExactAndSecondWriteByteIdentical) {
  ScopedTempDir a, b;
  const Dataset written = SmallDatasetWithChanges();
  ASSERT_TRUE(WriteDataset(written, a.path()).ok());
  EXPECT_EQ(ReadFile(a.path() / kTagChangesFile).substr(0, 27), kHeader);
  StatusOr<Dataset> read = ReadDataset(a.path());
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(DatasetDifference(written, *read), "");
  EXPECT_EQ(read->tag_changes, written.tag_changes);
  ASSERT_TRUE(WriteDataset(*read, b.path()).ok());
  EXPECT_EQ(ReadFile(a.path() / kTagChangesFile), ReadFile(b.path() / kTagChangesFile));
}

TEST(TagChangesRoundTripTest, StaleFileIsRemovedWhenThereAreNoChanges) {
  ScopedTempDir dir;
  Dataset d = SmallDatasetWithChanges();
  ASSERT_TRUE(WriteDataset(d, dir.path()).ok());
  ASSERT_TRUE(std::filesystem::exists(dir.path() / kTagChangesFile));
  d.tag_changes.clear();
  ASSERT_TRUE(WriteDataset(d, dir.path()).ok());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / kTagChangesFile));
}

TEST(TagChangesRoundTripTest, DifferenceNoticesAChangedChange) {
  const Dataset a = SmallDatasetWithChanges();
  Dataset b = a;
  b.tag_changes[1].x_m = std::nextafter(b.tag_changes[1].x_m, 1e9);
  EXPECT_THAT(DatasetDifference(a, b), HasSubstr("tag_changes.csv record 1"));
  b.tag_changes.pop_back();
  EXPECT_THAT(DatasetDifference(a, b), HasSubstr("tag_changes.csv: 3 vs 2 changes"));
}

TEST(TagChangesValidationTest, WriterRefusesWhatTheReaderWould) {
  Dataset d = SmallDatasetWithChanges();
  std::swap(d.tag_changes[0], d.tag_changes[2]);
  EXPECT_THAT(ValidateDataset(d).message(), HasSubstr("changes must be in time order"));
  d = SmallDatasetWithChanges();
  d.tag_changes[0].kind = slam::TagChangeKind::kAppeared;
  EXPECT_THAT(ValidateDataset(d).message(),
              HasSubstr("tag_changes.csv: change 0 (EPC " + std::string(kEpc1) + "): epc: EPC " +
                        kEpc1 + " appeared while it is present"));
  d = SmallDatasetWithChanges();
  d.tag_changes[2].y_m = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ValidateDataset(d).message(), HasSubstr("y_m is not finite"));
  ScopedTempDir dir;
  EXPECT_FALSE(WriteDataset(d, dir.path()).ok());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / kTagChangesFile));
}

}  // namespace
}  // namespace tagfleet::io
