#include "io/tag_map_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;

constexpr char kHeader[] = "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen";

TEST(TagMapCsvTest, ReadsTheMapperFormatWithAndWithoutRobot) {
  const std::string without = std::string(kHeader) +
                              "\n# a comment\n"
                              "3034f87de40000000000000a,1.5,-2,0.04,0.001,0.05,12,1000.25\n";
  TagMapCsvOptions options;
  options.default_robot = "r9";
  auto a = ParseTagMapCsv(without, "t.csv", options);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->size(), 1u);
  const TagMapRow& e = (*a)[0];
  EXPECT_EQ(e.epc.ToString(), "3034F87DE40000000000000A");
  EXPECT_EQ(e.x_m, 1.5);
  EXPECT_EQ(e.y_m, -2.0);
  EXPECT_EQ(e.cov_xx_m2, 0.04);
  EXPECT_EQ(e.cov_xy_m2, 0.001);
  EXPECT_EQ(e.cov_yy_m2, 0.05);
  EXPECT_EQ(e.n_reads, 12);
  EXPECT_EQ(e.last_seen_s, 1000.25);
  EXPECT_EQ(e.last_robot, "r9");
  EXPECT_EQ(e.num_modes, 1);

  // Reordered columns with a robot column: the round trip is exact.
  auto b = ParseTagMapCsv(FormatTagMapCsv(*a), "t2.csv", options);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(*b, *a);
  auto c = ParseTagMapCsv(
      "robot,epc,y,x,cov_yy,cov_xy,cov_xx,last_seen,n_reads\n"
      "r2,3034F87DE40000000000000B,1,2,0.1,0,0.2,5,1\n",
      "t3.csv");
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ((*c)[0].last_robot, "r2");
  EXPECT_EQ((*c)[0].x_m, 2.0);
  EXPECT_EQ((*c)[0].cov_xx_m2, 0.2);
}

TEST(TagMapCsvTest, ReadsWhatTheMapperWritesWithItsModesColumn) {
  auto r = ParseTagMapCsv(
      "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes\n"
      "3034F87DE40000000000000C,12.25,3.5,0.0625,-0.01,0.09,41,1718.5,r3,2\n",
      "DATA/tags_estimated.csv");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0].x_m, 12.25);
  EXPECT_EQ((*r)[0].cov_xy_m2, -0.01);
  EXPECT_EQ((*r)[0].n_reads, 41);
  EXPECT_EQ((*r)[0].last_robot, "r3");
  EXPECT_EQ((*r)[0].num_modes, 2);
  // A file from before the state column: every tag present; written back with the column.
  EXPECT_EQ((*r)[0].state, slam::TagState::kPresent);
  EXPECT_EQ(FormatTagMapCsv(*r),
            "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state\n"
            "3034F87DE40000000000000C,12.25,3.5,0.0625,-0.01,0.09,41,1718.5,r3,2,present\n");
}

TEST(TagMapCsvTest, StateColumnRoundTripsAndRefusesUnknownStates) {
  const std::string text =
      "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,robot,modes,state\n"
      "3034F87DE40000000000000C,1,2,0.5,0,0.5,1,10,r1,1,unplaced\n"
      "3034F87DE40000000000000D,3,4,0.1,0,0.1,9,11,r1,1,present\n"
      "3034F87DE40000000000000E,5,6,0.1,0,0.1,9,12,r1,1,missing\n";
  auto r = ParseTagMapCsv(text, "s.csv");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].state, slam::TagState::kUnplaced);
  EXPECT_EQ((*r)[1].state, slam::TagState::kPresent);
  // A reserved state reads too: the column takes the whole vocabulary (slam/core/tag_state.h).
  EXPECT_EQ((*r)[2].state, slam::TagState::kMissing);
  EXPECT_EQ(FormatTagMapCsv(*r), text);
  auto bad = ParseTagMapCsv(
      "epc,x,y,cov_xx,cov_xy,cov_yy,n_reads,last_seen,state\n"
      "3034F87DE40000000000000C,1,2,0.5,0,0.5,1,10,lost\n",
      "s.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("s.csv:2: field \"state\""));
  EXPECT_THAT(bad.status().message(),
              HasSubstr("not a tag state (present, moved, missing or unplaced)"));
}

TEST(TagMapCsvTest, ErrorsNameFileLineAndField) {
  const std::string h = std::string(kHeader) + ",robot\n";
  struct Case {
    std::string row;
    std::string message;
  } cases[] = {
      {"XYZ,1,2,0.1,0,0.1,1,0,r1", "t.csv:2: field \"epc\""},
      {"3034F87DE40000000000000A,nan,2,0.1,0,0.1,1,0,r1", "field \"x\""},
      {"3034F87DE40000000000000A,1,2e7,0.1,0,0.1,1,0,r1", "beyond ±1e6 m"},
      {"3034F87DE40000000000000A,1,2,-0.1,0,0.1,1,0,r1", "variance is negative"},
      {"3034F87DE40000000000000A,1,2,0.1,0.5,0.1,1,0,r1", "not positive semi-definite"},
      {"3034F87DE40000000000000A,1,2,0.1,0,0.1,0,0,r1", "at least 1"},
      {"3034F87DE40000000000000A,1,2,0.1,0,0.1,2.5,0,r1", "whole number"},
      {"3034F87DE40000000000000A,1,2,0.1,0,0.1,1,-3,r1", "stamp is negative"},
      {"3034F87DE40000000000000A,1,2,0.1,0,0.1,1,0,bad robot", "not a robot id"},
      {"3034F87DE40000000000000A,1,2,0.1,0,0.1,1,0," + std::string(65, 'r'), "not a robot id"},
  };
  for (const Case& c : cases) {
    auto r = ParseTagMapCsv(h + c.row + "\n", "t.csv");
    ASSERT_FALSE(r.ok()) << c.row;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << c.row;
    EXPECT_THAT(r.status().message(), HasSubstr(c.message)) << c.row;
  }
  auto dup = ParseTagMapCsv(h + "3034F87DE40000000000000A,1,2,0.1,0,0.1,1,0,r1\n" +
                                "3034f87de40000000000000a,1,2,0.1,0,0.1,1,0,r1\n",
                            "t.csv");
  EXPECT_THAT(dup.status().message(), HasSubstr("t.csv:3"));
  EXPECT_THAT(dup.status().message(), HasSubstr("already listed on line 2"));
  EXPECT_FALSE(ParseTagMapCsv("epc,x,y\n", "t.csv").ok());  // Columns missing.
  EXPECT_THAT(ParseTagMapCsv(std::string(kHeader) + ",modes\n" +
                                 "3034F87DE40000000000000A,1,2,0.1,0,0.1,1,0,0\n",
                             "t.csv")
                  .status()
                  .message(),
              HasSubstr("field \"modes\""));
}

}  // namespace
}  // namespace tagfleet::io
