// What the reader accepts, so that logs from outside the project can be fed in.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/dataset.h"
#include "io/dataset_test_util.h"

namespace tagfleet::io {
namespace {

using ::testing::ElementsAre;
using testing::ScopedTempDir;
using testing::WriteFile;

constexpr char kEpc1[] = "E20000000000000000000001";
constexpr char kEpc2[] = "E2000000000000000000ABCD";

StatusOr<Dataset> ReadWith(const ScopedTempDir& dir, const std::string& odometry,
                           const std::string& rfid) {
  WriteFile(dir.path() / "odometry.csv", odometry);
  WriteFile(dir.path() / "rfid.jsonl", rfid);
  return ReadDataset(dir.path());
}

TEST(DatasetReaderTest, ExtraAndReorderedColumnsCrlfCommentsAndBom) {
  ScopedTempDir dir;
  const std::string odometry =
      "\xEF\xBB\xBF# exported by a fleet manager\r\n"
      "seq,theta,robot,y,x,t,battery\r\n"
      "\r\n"
      "1,0.5,r1,2,1,0,99\r\n"
      "# pause\r\n"
      "2,0.25,r1,4,3,1.5,98\r\n";
  const std::string rfid =
      "# reader log\r\n"
      "{\"robot\":\"r1\",\"t\":1,\"seq\":7,\"rssi\":[1,2],\"reads\":{\"right\":{},\"left\":{}}}"
      "\r\n";
  StatusOr<Dataset> d = ReadWith(dir, odometry, rfid);
  ASSERT_TRUE(d.ok()) << d.status().message();
  ASSERT_EQ(d->odometry.size(), 2u);
  EXPECT_EQ(d->odometry[1].stamp_s, 1.5);
  EXPECT_EQ(d->odometry[1].pose.x_m, 3.0);
  EXPECT_EQ(d->odometry[1].pose.y_m, 4.0);
  EXPECT_EQ(d->odometry[1].pose.theta_rad, 0.25);
  EXPECT_THAT(d->antenna_names, ElementsAre("left", "right"));
  ASSERT_EQ(d->inquiries.size(), 1u);
  EXPECT_EQ(d->inquiries[0].fingerprint.antennas.size(), 2u);
}

TEST(DatasetReaderTest, QuotedCsvFields) {
  ScopedTempDir dir;
  StatusOr<Dataset> d = ReadWith(dir, "\"robot\",\"t\",x,y,theta\n\"r1\", \"0\" ,1,2,3\n", "");
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->odometry[0].robot, "r1");
  EXPECT_EQ(d->odometry[0].pose.theta_rad, 3.0);
}

TEST(DatasetReaderTest, EpcsAreCaseInsensitiveAcrossFiles) {
  ScopedTempDir dir;
  std::string lower = kEpc2;
  for (char& c : lower) c = static_cast<char>(std::tolower(c));
  WriteFile(dir.path() / "tags.csv",
            std::string("epc,x,y\n") + kEpc1 + ",1,1\n" + lower + ",2,2\n");
  StatusOr<Dataset> d = ReadWith(
      dir, "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,0,0,0\n",
      "{\"robot\":\"r1\",\"t\":0.5,\"reads\":{\"a\":{\"" + std::string(kEpc2) + "\":2}}}\n");
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->tags.size(), 2u);
  // Tags of tags.csv come first, so tag index i is tag_truth[i].
  EXPECT_EQ(d->tags.epc(1), d->tag_truth[1].epc);
  EXPECT_EQ(d->tag_truth[1].epc.ToString(), kEpc2);
  EXPECT_THAT(d->inquiries[0].fingerprint.antennas[0], ElementsAre(slam::TagCount{1, 2}));
}

TEST(DatasetReaderTest, ZeroCountsDroppedAndIntegralFloatsAccepted) {
  ScopedTempDir dir;
  StatusOr<Dataset> d = ReadWith(dir, "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,0,0,0\n",
                                 "{\"robot\":\"r1\",\"t\":1,\"reads\":{\"a\":{\"" +
                                     std::string(kEpc1) + "\":0,\"" + kEpc2 + "\":3.0}}}\n");
  ASSERT_TRUE(d.ok()) << d.status().message();
  const auto& counts = d->inquiries[0].fingerprint.antennas[0];
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_EQ(d->tags.epc(counts[0].tag).ToString(), kEpc2);
  EXPECT_EQ(counts[0].count, 3u);
}

TEST(DatasetReaderTest, InterleavedRobotsAreGroupedInOdometryOrder) {
  ScopedTempDir dir;
  const std::string odometry =
      "robot,t,x,y,theta\nb,0,0,0,0\na,0,1,0,0\nb,1,0,0,0\na,1,1,0,0\nb,2,0,0,0\n";
  const std::string rfid =
      "{\"robot\":\"a\",\"t\":0.5,\"reads\":{\"l\":{}}}\n"
      "{\"robot\":\"b\",\"t\":0,\"reads\":{\"l\":{}}}\n"
      "{\"robot\":\"a\",\"t\":1,\"reads\":{\"l\":{}}}\n"
      "{\"robot\":\"b\",\"t\":2,\"reads\":{\"l\":{}}}\n";
  StatusOr<Dataset> d = ReadWith(dir, odometry, rfid);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_THAT(d->Robots(), ElementsAre("b", "a"));
  std::vector<std::string> order;
  for (const auto& p : d->odometry) order.push_back(p.robot + "@" + std::to_string(int(p.stamp_s)));
  EXPECT_THAT(order, ElementsAre("b@0", "b@1", "b@2", "a@0", "a@1"));
  // Inquiries exactly at the ends of the odometry span are inside it.
  ASSERT_EQ(d->inquiries.size(), 4u);
  EXPECT_EQ(d->inquiries[0].robot, "b");
  EXPECT_EQ(d->inquiries[3].robot, "a");
  EXPECT_EQ(d->InquiriesOf("a").size(), 2u);
  EXPECT_EQ(d->OdometryOf("b").size(), 3u);
  EXPECT_TRUE(d->GroundTruthOf("b").empty());
  EXPECT_FALSE(d->has_ground_truth());
}

TEST(DatasetReaderTest, EmptyLogsAreAValidDataset) {
  ScopedTempDir dir;
  StatusOr<Dataset> d = ReadWith(dir, "robot,t,x,y,theta\n", "");
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_TRUE(d->odometry.empty());
  EXPECT_TRUE(d->inquiries.empty());
  EXPECT_TRUE(d->antenna_names.empty());
}

}  // namespace
}  // namespace tagfleet::io
