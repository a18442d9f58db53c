#include "io/robot_stream_line.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tagfleet::io {
namespace {

const std::vector<std::string> kAntennas = {"left", "right"};

StatusOr<StreamRecord> Parse(std::string_view line, slam::TagDictionary& tags) {
  return ParseRobotStreamLine(line, "r1", kAntennas, tags);
}

TEST(RobotStreamLineTest, ParsesOdometryAndInquiry) {
  slam::TagDictionary tags;
  auto odo = Parse(R"({"type":"odometry","t":1.5,"x":0.25,"y":-1,"theta":0.5,"battery":7})", tags);
  ASSERT_TRUE(odo.ok()) << odo.status().ToString();
  const auto& o = std::get<StreamOdometry>(*odo);
  EXPECT_EQ(o.stamp_s, 1.5);
  EXPECT_EQ(o.pose.x_m, 0.25);
  EXPECT_EQ(o.pose.y_m, -1.0);
  EXPECT_EQ(o.pose.theta_rad, 0.5);

  auto inq = Parse(
      R"({"type":"inquiry","robot":"r1","t":2,"reads":{"right":{"e20000000000000000000001":3,)"
      R"("E20000000000000000000002":0}}})",
      tags);
  ASSERT_TRUE(inq.ok()) << inq.status().ToString();
  const auto& q = std::get<StreamInquiry>(*inq);
  EXPECT_EQ(q.stamp_s, 2.0);
  ASSERT_EQ(q.fingerprint.antennas.size(), 2u);
  EXPECT_TRUE(q.fingerprint.antennas[0].empty());   // left left out: detected nothing
  ASSERT_EQ(q.fingerprint.antennas[1].size(), 1u);  // zero counts dropped
  EXPECT_EQ(tags.epc(q.fingerprint.antennas[1][0].tag).ToString(), "E20000000000000000000001");
  EXPECT_EQ(q.fingerprint.antennas[1][0].count, 3u);
}

TEST(RobotStreamLineTest, FormatReadsBack) {
  slam::TagDictionary tags;
  const slam::TagIndex a = tags.Intern(*slam::Epc::Parse("E20000000000000000000009"));
  slam::Fingerprint fp;
  fp.antennas = {{{a, 4}}, {}};
  const std::string line = FormatStreamInquiry(3.25, kAntennas, fp, tags);
  EXPECT_EQ(line,
            "{\"type\":\"inquiry\",\"t\":3.25,\"reads\":{\"left\":{\"E20000000000000000000009\":4},"
            "\"right\":{}}}\n");
  auto back = Parse(std::string_view(line).substr(0, line.size() - 1), tags);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(std::get<StreamInquiry>(*back).fingerprint, fp);
  const std::string odo = FormatStreamOdometry(0.1, slam::Pose2(1e-3, 2, -0.7));
  auto o = Parse(std::string_view(odo).substr(0, odo.size() - 1), tags);
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(std::get<StreamOdometry>(*o).pose.y_m, 2.0);
}

TEST(RobotStreamLineTest, RefusesBadLinesWithTheReason) {
  slam::TagDictionary tags;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"type":"odometry","t":1,"x":0,"y":0})", "field \"theta\": missing"},
      {R"({"type":"odometry","t":1,"x":"a","y":0,"theta":0})", "field \"x\": expected a number"},
      {R"({"type":"odometry","t":1,"x":1e300,"y":0,"theta":0})", "field \"x\": 1e+300 is outside"},
      {R"({"type":"inquiry","t":1,"reads":{"top":{}}})", "field \"reads.top\": unknown antenna"},
      {R"({"type":"inquiry","t":1,"reads":{"left":{"XYZ":1}}})", "not an EPC-96"},
      {R"({"type":"inquiry","t":1,"reads":{"left":{"E20000000000000000000001":-1}}})",
       "is negative"},
      {R"({"type":"inquiry","robot":"r2","t":1,"reads":{}})", "field \"robot\""},
      {R"({"type":"gps","t":1})", "field \"type\""},
      {R"({"t":1})", "field \"type\": missing"},
      {R"({"type":"inquiry","t":1,"t":2,"reads":{}})", "appears twice"},
      {"{\"type\":\"odometry\",", "invalid JSON"},
      {"[1,2]", "expected a JSON object"},
  };
  for (const auto& [line, expected] : cases) {
    auto r = Parse(line, tags);
    ASSERT_FALSE(r.ok()) << line;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find(expected), std::string::npos)
        << line << " -> " << r.status().message();
  }
}

}  // namespace
}  // namespace tagfleet::io
