// Pose-graph files with values outside the documented ranges, a FIX of a missing vertex, binary
// garbage and oversized lines: refused with file, line and reason, bad bytes escaped.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "io/g2o_format.h"
#include "io/value_ranges.h"

namespace tagfleet::io {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kVertices = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";

std::string ParseError(std::string_view text) {
  StatusOr<PoseGraphFile> f = ParsePoseGraph(text, "bad.g2o");
  EXPECT_FALSE(f.ok());
  if (f.ok()) return "";
  EXPECT_EQ(f.status().code(), StatusCode::kInvalidArgument);
  return f.status().message();
}

TEST(G2oLimitsTest, HugeVertexCoordinateAndAngle) {
  EXPECT_EQ(ParseError("VERTEX_SE2 0 1e308 0 0\n"),
            "bad.g2o:1: field 2 (x) of VERTEX_SE2: 1e+308 is outside [-1e6, 1e6] m");
  EXPECT_EQ(ParseError("VERTEX2 0 0 0 1e300\n"),
            "bad.g2o:1: field 4 (theta) of VERTEX2: 1e+300 is outside [-1e6, 1e6] rad");
}

TEST(G2oLimitsTest, HugeMeasurementAndInformation) {
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1e308 0 0 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 3 (dx) of EDGE_SE2: 1e+308 is outside [-1e6, 1e6] m");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1 0 1e300 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 5 (dtheta) of EDGE_SE2: 1e+300 is outside [-1e6, 1e6] rad");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1 0 0 1e300 0 0 1 0 1\n"),
            "bad.g2o:3: field 6 (I11) of EDGE_SE2: 1e+300 is outside [-1e12, 1e12]");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2_PRIOR 0 0 -5e6 0 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 3 (y) of EDGE_SE2_PRIOR: -5e+06 is outside [-1e6, 1e6] m");
}

TEST(G2oLimitsTest, ValuesAtTheBoundsGiveAFiniteChi2) {
  StatusOr<PoseGraphFile> f = ParsePoseGraph(
      "VERTEX_SE2 0 -1e6 -1e6 -1e6\nVERTEX_SE2 1 1e6 1e6 1e6\n"
      "EDGE_SE2 0 1 -1e6 1e6 0 1e12 0 0 1e12 0 1e12\n",
      "edge.g2o");
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_TRUE(std::isfinite(slam::TotalChi2(f->graph)));
}

TEST(G2oLimitsTest, FixOfAMissingVertexNamesFileAndLine) {
  EXPECT_EQ(ParseError(kVertices + "# anchor\nFIX 99\n"),
            "bad.g2o:4: FIX names vertex 99, which the file does not define");
  EXPECT_TRUE(ParsePoseGraph(kVertices + "FIX 1\n", "ok.g2o").ok());
  // Edges-only files define the vertices their edges name.
  EXPECT_TRUE(ParsePoseGraph("EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\nFIX 4\n", "ok.g2o").ok());
  EXPECT_EQ(ParseError("EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\nFIX 5\n"),
            "bad.g2o:2: FIX names vertex 5, which the file does not define");
}

TEST(G2oLimitsTest, BinaryGarbageIsEscapedInTheMessage) {
  const std::string error =
      ParseError(std::string("\x7f"
                             "ELF\x02\x01\x1b[2J\x9b\xff\x00zz",
                             13));
  EXPECT_EQ(error,
            "bad.g2o:1: unsupported record type \"\\x7fELF\\x02\\x01\\x1b[2J\\x9b\\xff\\x00\"");
  EXPECT_THAT(ParseError("VERTEX_SE2 0 \x1b]0;x\x07 0 0\n"),
              HasSubstr("field 2 (x) of VERTEX_SE2: \"\\x1b]0;x\\x07\" is not a finite number"));
  EXPECT_THAT(ParseError("VERTEX_SE2 \xe2\x80\xae 0 0 0\n"), Not(HasSubstr("\xe2")));
}

TEST(G2oLimitsTest, LineOfMillionsOfFieldsIsRefusedEarly) {
  std::string fields = "EDGE_SE2";
  for (int i = 0; i < 200; ++i) fields += " 1";
  EXPECT_EQ(ParseError(kVertices + fields + "\n"),
            "bad.g2o:3: EDGE_SE2 needs 11 fields after the tag, found more");
  std::string huge = "VERTEX_SE2";
  while (huge.size() <= kMaxLineBytes) huge += " 0";
  EXPECT_EQ(ParseError(huge + "\n"), "bad.g2o:1: line is " + std::to_string(huge.size()) +
                                         " bytes long, more than the limit of 1048576 bytes");
}

}  // namespace
}  // namespace tagfleet::io
