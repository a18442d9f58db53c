// Seeded garbage and mutated datasets: the reader either accepts or names file and line, and
// never crashes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <regex>

#include "io/dataset.h"
#include "io/dataset_test_util.h"
#include "io/layout_csv.h"
#include "io/pose_csv.h"
#include "io/rfid_jsonl.h"
#include "io/tag_changes_csv.h"
#include "io/tags_csv.h"

namespace tagfleet::io {
namespace {

using testing::ReadFile;
using testing::ScopedTempDir;
using testing::WriteFile;

// Bytes that matter to the parsers, plus a few arbitrary ones.
constexpr char kAlphabet[] =
    "0123456789eE+-.,\"{}[]:\\ \t\r\n#abcdefrtxyEA_nulltruefalse\x01\x7f\xc3\xa9\xff";

std::string RandomLine(std::mt19937& rng) {
  std::string line;
  const size_t length = rng() % 80;
  for (size_t i = 0; i < length; ++i) line += kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
  return line;
}

std::string Mutate(std::string text, std::mt19937& rng) {
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const size_t pos = text.empty() ? 0 : rng() % (text.size() + 1);
    switch (rng() % 5) {
      case 0:  // Insert a random byte.
        text.insert(pos, 1, kAlphabet[rng() % (sizeof(kAlphabet) - 1)]);
        break;
      case 1:  // Delete a short range.
        if (pos < text.size()) text.erase(pos, 1 + rng() % 8);
        break;
      case 2:  // Insert a garbage line.
        text.insert(pos, RandomLine(rng) + "\n");
        break;
      case 3:  // Overwrite a byte.
        if (pos < text.size()) text[pos] = kAlphabet[rng() % (sizeof(kAlphabet) - 1)];
        break;
      default:  // Truncate.
        text.resize(pos);
        break;
    }
  }
  return text;
}

Dataset SmallDataset() {
  Dataset d;
  d.antenna_names = {"left", "right"};
  const slam::Epc a = *slam::Epc::Parse("E20000000000000000000001");
  const slam::Epc b = *slam::Epc::Parse("E2000000000000000000BEEF");
  d.tags.Intern(a);
  d.tags.Intern(b);
  d.tag_truth = {{a, 1.5, 2.0}, {b, -3.0, 0.25}};
  for (int i = 0; i < 6; ++i) {
    d.odometry.push_back({"r1", 0.5 * i, slam::Pose2(0.1 * i, 0.2, 0.01 * i)});
    d.odometry.push_back({"r2", 0.5 * i, slam::Pose2(-0.1 * i, 3.0, 1.0)});
    d.ground_truth.push_back({"r1", 0.5 * i, slam::Pose2(0.1 * i, 0.0, 0.0)});
  }
  for (int i = 0; i < 4; ++i) {
    d.inquiries.push_back({"r1", 0.6 * i, slam::Fingerprint{{{{0, 2}}, {{1, 1}}}}});
    d.inquiries.push_back({"r2", 0.7 * i, slam::Fingerprint{{{}, {{0, 1}, {1, 4}}}}});
  }
  d.layout = {{"rack", 0, 0, 1, 4}};
  const slam::Epc c = *slam::Epc::Parse("E2000000000000000000C0DE");
  d.tags.Intern(c);
  d.tag_changes = {{0.75, a, slam::TagChangeKind::kMoved, 4.0, 2.5},
                   {1.0, c, slam::TagChangeKind::kAppeared, -1.0, 0.5},
                   {1.25, b, slam::TagChangeKind::kMissing, -3.0, 0.25}};
  return d;
}

TEST(DatasetFuzzTest, MutatedFilesAreAcceptedOrRejectedWithFileAndLine) {
  ScopedTempDir original;
  ASSERT_TRUE(WriteDataset(SmallDataset(), original.path()).ok());
  const std::vector<std::string> files = {kOdometryFile, kRfidFile,   kGroundTruthFile,
                                          kTagsFile,     kLayoutFile, kTagChangesFile};
  std::vector<std::string> contents;
  for (const auto& f : files) contents.push_back(ReadFile(original.path() / f));
  const std::regex located(
      R"((odometry\.csv|rfid\.jsonl|ground_truth\.csv|tags\.csv|layout\.csv|tag_changes\.csv):[0-9]+: )");

  std::mt19937 rng(20240601);
  int rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    ScopedTempDir dir;
    const size_t victim = rng() % files.size();
    for (size_t f = 0; f < files.size(); ++f) {
      WriteFile(dir.path() / files[f], f == victim ? Mutate(contents[f], rng) : contents[f]);
    }
    StatusOr<Dataset> d = ReadDataset(dir.path());
    if (d.ok()) continue;
    ++rejected;
    EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument) << d.status().message();
    EXPECT_TRUE(std::regex_search(d.status().message(), located))
        << "trial " << trial << ": " << d.status().message();
    EXPECT_NE(d.status().message().find(files[victim]), std::string::npos)
        << "trial " << trial << ": " << d.status().message();
  }
  EXPECT_GT(rejected, 100);  // The mutations do hit the parsers.
}

TEST(DatasetFuzzTest, ParsersSurviveRandomGarbage) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text;
    const int lines = static_cast<int>(rng() % 6);
    if (trial % 2 == 0) text = "robot,t,x,y,theta\n";
    for (int i = 0; i < lines; ++i) text += RandomLine(rng) + "\n";
    slam::TagDictionary tags;
    const StatusOr<RfidLog> rfid = ParseRfidJsonl(text, "g.jsonl", tags);
    const StatusOr<std::vector<slam::StampedPose>> poses = ParsePoseCsv(text, "g.csv");
    const StatusOr<std::vector<TagTruth>> truth = ParseTagsCsv(text, "g.csv", tags);
    const StatusOr<std::vector<LayoutRect>> layout = ParseLayoutCsv(text, "g.csv");
    const StatusOr<std::vector<TagChangeTruth>> changes =
        ParseTagChangesCsv(text, "g.csv", truth.ok() ? *truth : std::vector<TagTruth>{}, tags);
    if (!rfid.ok()) {
      EXPECT_EQ(rfid.status().message().rfind("g.jsonl:", 0), 0u);
    }
    if (!poses.ok()) {
      EXPECT_EQ(poses.status().message().rfind("g.csv:", 0), 0u);
    }
    if (!truth.ok()) {
      EXPECT_EQ(truth.status().message().rfind("g.csv:", 0), 0u);
    }
    if (!layout.ok()) {
      EXPECT_EQ(layout.status().message().rfind("g.csv:", 0), 0u);
    }
    if (!changes.ok()) {
      EXPECT_EQ(changes.status().message().rfind("g.csv:", 0), 0u);
    }
  }
}

TEST(DatasetFuzzTest, DeeplyNestedJsonIsRejected) {
  slam::TagDictionary tags;
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  const StatusOr<RfidLog> log = ParseRfidJsonl(nested, "deep.jsonl", tags);
  EXPECT_FALSE(log.ok());
  EXPECT_EQ(log.status().message(),
            "deep.jsonl:1: JSON nested deeper than 8 levels (an inquiry needs 3)");
}

}  // namespace
}  // namespace tagfleet::io
