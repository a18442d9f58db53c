#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "io/dataset.h"
#include "io/dataset_compare.h"
#include "io/dataset_test_util.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::ScopedTempDir;

slam::Epc RandomEpc(std::mt19937_64& rng) {
  static constexpr char kHex[] = "0123456789abcdefABCDEF";
  std::string text;
  for (int i = 0; i < slam::Epc::kHexDigits; ++i) text += kHex[rng() % 22];
  return *slam::Epc::Parse(text);
}

// Several robots, two antennas, reads that are often empty, ground truth for only some robots,
// values that do not have short decimal forms.
Dataset RandomDataset(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> coord(-1e3, 1e3);
  std::uniform_real_distribution<double> step(1e-6, 0.7);
  Dataset d;
  d.antenna_names = {"left", "right"};
  for (int i = 0; i < 30; ++i) {
    TagTruth t{RandomEpc(rng), coord(rng), coord(rng) * 1e-7};
    if (d.tags.Find(t.epc)) continue;
    d.tags.Intern(t.epc);
    d.tag_truth.push_back(t);
  }
  for (int i = 0; i < 10; ++i) d.tags.Intern(RandomEpc(rng));  // Read but not in tags.csv.
  const std::vector<std::string> robots = {"r1", "robot_B-2.x", "r3"};
  for (size_t r = 0; r < robots.size(); ++r) {
    double t = coord(rng);
    std::vector<double> stamps;
    for (int i = 0; i < 40; ++i) {
      stamps.push_back(t);
      d.odometry.push_back({robots[r], t, slam::Pose2(coord(rng), coord(rng), coord(rng))});
      if (r != 1) {
        d.ground_truth.push_back(
            {robots[r], t + 0.01, slam::Pose2(coord(rng), 0.1 * i, 1e-300 * i)});
      }
      t += step(rng);
    }
    for (int i = 0; i < 25; ++i) {
      slam::Inquiry q;
      q.robot = robots[r];
      q.stamp_s = stamps.front() + (stamps.back() - stamps.front()) * i / 25.0;
      q.fingerprint.antennas.resize(2);
      for (auto& antenna : q.fingerprint.antennas) {
        const int reads = static_cast<int>(rng() % 4);  // 0 reads about every fourth time.
        for (int k = 0; k < reads; ++k) {
          antenna.push_back({static_cast<slam::TagIndex>(rng() % d.tags.size()),
                             static_cast<uint32_t>(1 + rng() % 9)});
        }
        slam::Canonicalize(antenna);
      }
      d.inquiries.push_back(std::move(q));
    }
  }
  d.layout = {{"rack", 0.0, 0.0, 1.25, 8.0}, {"wall", -0.1, -0.1, 20.0, 0.0}};
  return d;
}

TEST(DatasetRoundTripTest, WriteThenReadGivesEqualDatasets) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    ScopedTempDir dir;
    const Dataset written = RandomDataset(seed);
    ASSERT_TRUE(WriteDataset(written, dir.path()).ok());
    StatusOr<Dataset> read = ReadDataset(dir.path());
    ASSERT_TRUE(read.ok()) << read.status().message();
    EXPECT_EQ(DatasetDifference(written, *read), "") << "seed " << seed;
    EXPECT_EQ(read->Robots(), written.Robots());
    ASSERT_EQ(read->odometry.size(), written.odometry.size());
    for (size_t i = 0; i < written.odometry.size(); ++i) {
      EXPECT_EQ(read->odometry[i].stamp_s, written.odometry[i].stamp_s);
      EXPECT_EQ(read->odometry[i].pose.theta_rad, written.odometry[i].pose.theta_rad);
    }
    EXPECT_EQ(read->tag_truth, written.tag_truth);
    EXPECT_EQ(read->layout, written.layout);
  }
}

TEST(DatasetRoundTripTest, SecondWriteIsByteIdentical) {
  ScopedTempDir a, b;
  ASSERT_TRUE(WriteDataset(RandomDataset(9), a.path()).ok());
  StatusOr<Dataset> read = ReadDataset(a.path());
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_TRUE(WriteDataset(*read, b.path()).ok());
  for (const char* file : {kOdometryFile, kRfidFile, kGroundTruthFile, kTagsFile, kLayoutFile}) {
    EXPECT_EQ(ReadFile(a.path() / file), ReadFile(b.path() / file)) << file;
  }
}

TEST(DatasetRoundTripTest, EmptyAntennasAreWrittenExplicitly) {
  ScopedTempDir dir;
  Dataset d;
  d.antenna_names = {"left", "right"};
  d.odometry = {{"r1", 0.0, {}}, {"r1", 1.0, {}}};
  d.inquiries.push_back({"r1", 0.5, slam::Fingerprint{{{}, {}}}});
  ASSERT_TRUE(WriteDataset(d, dir.path()).ok());
  EXPECT_EQ(ReadFile(dir.path() / kRfidFile),
            "{\"robot\":\"r1\",\"t\":0.5,\"reads\":{\"left\":{},\"right\":{}}}\n");
  EXPECT_EQ(ReadFile(dir.path() / kOdometryFile), "robot,t,x,y,theta\nr1,0,0,0,0\nr1,1,0,0,0\n");
  StatusOr<Dataset> read = ReadDataset(dir.path());
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->inquiries, d.inquiries);
}

TEST(DatasetRoundTripTest, WriterSortsPerRobotByStamp) {
  ScopedTempDir dir;
  Dataset d;
  d.odometry = {{"b", 2.0, {}}, {"a", 1.0, {}}, {"b", 1.0, {}}, {"a", 0.0, {}}};
  ASSERT_TRUE(WriteDataset(d, dir.path()).ok());
  EXPECT_EQ(ReadFile(dir.path() / kOdometryFile),
            "robot,t,x,y,theta\nb,1,0,0,0\nb,2,0,0,0\na,0,0,0,0\na,1,0,0,0\n");
}

TEST(DatasetRoundTripTest, OptionalFilesOnlyWhenPresentAndStaleOnesRemoved) {
  ScopedTempDir dir;
  ASSERT_TRUE(WriteDataset(RandomDataset(3), dir.path()).ok());
  EXPECT_TRUE(std::filesystem::exists(dir.path() / kGroundTruthFile));
  Dataset bare;
  bare.odometry = {{"r1", 0.0, {}}};
  ASSERT_TRUE(WriteDataset(bare, dir.path()).ok());
  for (const char* file : {kGroundTruthFile, kTagsFile, kLayoutFile}) {
    EXPECT_FALSE(std::filesystem::exists(dir.path() / file)) << file;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / kRfidFile));
  StatusOr<Dataset> read = ReadDataset(dir.path());
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(DatasetDifference(bare, *read), "");
}

TEST(DatasetDifferenceTest, NoticesEachKindOfChange) {
  const Dataset base = RandomDataset(4);
  EXPECT_EQ(DatasetDifference(base, base), "");

  Dataset count = base;
  for (auto& q : count.inquiries) {
    if (!q.fingerprint.antennas[1].empty()) {
      ++q.fingerprint.antennas[1][0].count;
      break;
    }
  }
  EXPECT_THAT(DatasetDifference(base, count), HasSubstr("reads differ"));

  Dataset stamp = base;
  stamp.odometry[5].stamp_s = std::nextafter(stamp.odometry[5].stamp_s, 1e9);
  EXPECT_THAT(DatasetDifference(base, stamp), HasSubstr("odometry.csv record 5"));

  Dataset truth = base;
  truth.ground_truth.pop_back();
  EXPECT_THAT(DatasetDifference(base, truth), HasSubstr("ground_truth.csv"));

  Dataset tags = base;
  tags.tag_truth[0].x_m += 1.0;
  EXPECT_THAT(DatasetDifference(base, tags), HasSubstr("tags.csv"));

  Dataset antennas = base;
  antennas.antenna_names[1] = "back";
  EXPECT_THAT(DatasetDifference(base, antennas), HasSubstr("antenna names"));
}

TEST(DatasetDifferenceTest, IgnoresDictionaryAndAntennaOrder) {
  Dataset a;
  a.antenna_names = {"left", "right"};
  const slam::Epc e1 = *slam::Epc::Parse("E20000000000000000000001");
  const slam::Epc e2 = *slam::Epc::Parse("E20000000000000000000002");
  a.tags.Intern(e1);
  a.tags.Intern(e2);
  a.odometry = {{"r1", 0.0, {}}};
  a.inquiries.push_back({"r1", 0.0, slam::Fingerprint{{{{0, 1}}, {{1, 2}}}}});
  Dataset b;
  b.antenna_names = {"right", "left"};
  b.tags.Intern(e2);
  b.tags.Intern(e1);
  b.odometry = a.odometry;
  b.inquiries.push_back({"r1", 0.0, slam::Fingerprint{{{{0, 2}}, {{1, 1}}}}});
  EXPECT_EQ(DatasetDifference(a, b), "");
}

}  // namespace
}  // namespace tagfleet::io
