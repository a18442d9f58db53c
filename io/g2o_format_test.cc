#include "io/g2o_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "io/value_ranges.h"
#include "slam/graph/edge_error.h"
#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"

namespace tagfleet::io {
namespace {

using slam::EdgeKind;
using slam::NodeKey;
using slam::Pose2;
using ::testing::HasSubstr;
using ::testing::Not;

PoseGraphFile ParseOk(std::string_view text) {
  StatusOr<PoseGraphFile> f = ParsePoseGraph(text, "test.g2o");
  EXPECT_TRUE(f.ok()) << f.status().message();
  if (!f.ok()) std::abort();
  return std::move(f).value();
}

std::string ParseError(std::string_view text) {
  StatusOr<PoseGraphFile> f = ParsePoseGraph(text, "bad.g2o");
  EXPECT_FALSE(f.ok());
  return f.ok() ? "" : f.status().message();
}

TEST(G2oFormatTest, ReadsVerticesEdgesAndUpperTriangleInformation) {
  const PoseGraphFile f = ParseOk(
      "# a comment\n"
      "VERTEX_SE2 0 0 0 0\n"
      "\n"
      "VERTEX_SE2 1 1.5 -0.25 0.1\r\n"
      "VERTEX_SE2 7 2 2 3\n"
      "EDGE_SE2 0 1 1.4 -0.2 0.12 10 1 2 20 3 30\n"
      "EDGE_SE2 7 0 -2 -2 -3 5 0 0 5 0 9\n");
  EXPECT_EQ(f.num_file_vertices, 3u);
  EXPECT_EQ(f.format, "g2o");
  ASSERT_EQ(f.graph.num_nodes(), 3u);
  EXPECT_TRUE(slam::ApproxEqual(f.graph.node(1).estimate, Pose2(1.5, -0.25, 0.1), 0, 0));
  EXPECT_EQ(f.graph.node(2).key, (NodeKey{0, 7}));
  ASSERT_EQ(f.graph.num_edges(), 2u);
  const slam::GraphEdge& e = f.graph.edges()[0];
  EXPECT_EQ(e.kind, EdgeKind::kOdometry);
  EXPECT_EQ(f.graph.edges()[1].kind, EdgeKind::kLoopClosure);
  Eigen::Matrix3d expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  EXPECT_EQ(e.information, expected);
  EXPECT_TRUE(slam::ApproxEqual(e.measurement, Pose2(1.4, -0.2, 0.12), 0, 0));
}

TEST(G2oFormatTest, ToroInformationOrderIsXxXyYyTtXtYt) {
  const PoseGraphFile toro = ParseOk(
      "VERTEX2 0 0 0 0\nVERTEX2 1 1 2 0.5\n"
      "EDGE2 0 1 0.9 2.1 0.4 10 1 20 30 2 3\n");
  const PoseGraphFile g2o = ParseOk(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 2 0.5\n"
      "EDGE_SE2 0 1 0.9 2.1 0.4 10 1 2 20 3 30\n");
  EXPECT_EQ(toro.format, "toro");
  EXPECT_EQ(toro.graph.edges()[0].information, g2o.graph.edges()[0].information);
  EXPECT_DOUBLE_EQ(slam::TotalChi2(toro.graph), slam::TotalChi2(g2o.graph));
}

TEST(G2oFormatTest, EdgesOnlyFilesAreInitialisedByComposingOdometry) {
  const PoseGraphFile f = ParseOk(
      "EDGE_SE2 0 1 1 0 1.5707963267948966 1 0 0 1 0 1\n"
      "EDGE_SE2 1 2 1 0 1.5707963267948966 1 0 0 1 0 1\n"
      "EDGE_SE2 2 3 1 0 1.5707963267948966 1 0 0 1 0 1\n"
      "EDGE_SE2 3 0 1 0 1.5707963267948966 1 0 0 1 0 1\n");
  EXPECT_EQ(f.num_file_vertices, 0u);
  ASSERT_EQ(f.graph.num_nodes(), 4u);
  EXPECT_TRUE(slam::ApproxEqual(f.graph.node(2).estimate, Pose2(1, 1, M_PI), 1e-12, 1e-12));
  EXPECT_LT(slam::TotalChi2(f.graph), 1e-20);
}

TEST(G2oFormatTest, MalformedFilesNameFileLineAndProblem) {
  const std::string v = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
  EXPECT_EQ(ParseError(v + "EDGE_SE2 0 1 1 0 zero 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 5 (dtheta) of EDGE_SE2: \"zero\" is not a finite number");
  EXPECT_EQ(ParseError(v + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0\n"),
            "bad.g2o:3: EDGE_SE2 needs 11 fields after the tag, found 10");
  EXPECT_EQ(ParseError(v + "VERTEX_SE2 1 5 5 5\n"),
            "bad.g2o:3: duplicate vertex 1 (first defined on line 2)");
  EXPECT_EQ(ParseError(v + "\nEDGE_SE2 0 4 1 0 0 1 0 0 1 0 1\n"),
            "bad.g2o:4: edge refers to vertex 4, which the file does not define");
  EXPECT_EQ(ParseError(v + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 0\n"),
            "bad.g2o:3: information matrix is not positive definite");
  EXPECT_EQ(ParseError(v + "EDGE2 0 1 1 0 0 1 2 1 1 0 0\n"),
            "bad.g2o:3: information matrix is not positive definite");
  EXPECT_EQ(ParseError(v + "EDGE_SE2 1 1 1 0 0 1 0 0 1 0 1\n"),
            "bad.g2o:3: edge from vertex 1 to itself");
  EXPECT_EQ(ParseError("VERTEX_SE2 -1 0 0 0\n"),
            "bad.g2o:1: field 1 (id) of VERTEX_SE2: \"-1\" is not a vertex id");
  EXPECT_EQ(ParseError("VERTEX_SE2 0 nan 0 0\n"),
            "bad.g2o:1: field 2 (x) of VERTEX_SE2: \"nan\" is not a finite number");
  EXPECT_EQ(ParseError(v + "VERTEX_XY 2 1 1\n"),
            "bad.g2o:3: unsupported record type \"VERTEX_XY\"");
  EXPECT_EQ(ParseError(v + "FIX 0\nFIX 1\n"),
            "bad.g2o:4: FIX of more than one vertex is not supported (the gauge is one anchor "
            "per connected component)");
  EXPECT_EQ(ParseError("# nothing\n\n"), "bad.g2o: no vertices or edges");
}

// Values outside the documented ranges (value_ranges.h), a FIX of a missing vertex, binary
// garbage and oversized lines.
const std::string kVertices = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";

TEST(G2oFormatTest, HugeVertexCoordinateAndAngle) {
  EXPECT_EQ(ParseError("VERTEX_SE2 0 1e308 0 0\n"),
            "bad.g2o:1: field 2 (x) of VERTEX_SE2: 1e+308 is outside [-1e6, 1e6] m");
  EXPECT_EQ(ParseError("VERTEX2 0 0 0 1e300\n"),
            "bad.g2o:1: field 4 (theta) of VERTEX2: 1e+300 is outside [-1e6, 1e6] rad");
}

TEST(G2oFormatTest, HugeMeasurementAndInformation) {
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1e308 0 0 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 3 (dx) of EDGE_SE2: 1e+308 is outside [-1e6, 1e6] m");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1 0 1e300 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 5 (dtheta) of EDGE_SE2: 1e+300 is outside [-1e6, 1e6] rad");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2 0 1 1 0 0 1e300 0 0 1 0 1\n"),
            "bad.g2o:3: field 6 (I11) of EDGE_SE2: 1e+300 is outside [-1e12, 1e12]");
  EXPECT_EQ(ParseError(kVertices + "EDGE_SE2_PRIOR 0 0 -5e6 0 1 0 0 1 0 1\n"),
            "bad.g2o:3: field 3 (y) of EDGE_SE2_PRIOR: -5e+06 is outside [-1e6, 1e6] m");
}

TEST(G2oFormatTest, ValuesAtTheBoundsGiveAFiniteChi2) {
  StatusOr<PoseGraphFile> f = ParsePoseGraph(
      "VERTEX_SE2 0 -1e6 -1e6 -1e6\nVERTEX_SE2 1 1e6 1e6 1e6\n"
      "EDGE_SE2 0 1 -1e6 1e6 0 1e12 0 0 1e12 0 1e12\n",
      "edge.g2o");
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_TRUE(std::isfinite(slam::TotalChi2(f->graph)));
}

TEST(G2oFormatTest, FixOfAMissingVertexNamesFileAndLine) {
  EXPECT_EQ(ParseError(kVertices + "# anchor\nFIX 99\n"),
            "bad.g2o:4: FIX names vertex 99, which the file does not define");
  EXPECT_TRUE(ParsePoseGraph(kVertices + "FIX 1\n", "ok.g2o").ok());
  // Edges-only files define the vertices their edges name.
  EXPECT_TRUE(ParsePoseGraph("EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\nFIX 4\n", "ok.g2o").ok());
  EXPECT_EQ(ParseError("EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\nFIX 5\n"),
            "bad.g2o:2: FIX names vertex 5, which the file does not define");
}

TEST(G2oFormatTest, BinaryGarbageIsEscapedInTheMessage) {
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

TEST(G2oFormatTest, LineOfMillionsOfFieldsIsRefusedEarly) {
  std::string fields = "EDGE_SE2";
  for (int i = 0; i < 200; ++i) fields += " 1";
  EXPECT_EQ(ParseError(kVertices + fields + "\n"),
            "bad.g2o:3: EDGE_SE2 needs 11 fields after the tag, found more");
  std::string huge = "VERTEX_SE2";
  while (huge.size() <= kMaxLineBytes) huge += " 0";
  EXPECT_EQ(ParseError(huge + "\n"), "bad.g2o:1: line is " + std::to_string(huge.size()) +
                                         " bytes long, more than the limit of 1048576 bytes");
}

TEST(G2oFormatTest, MissingFileIsNotFound) {
  const StatusOr<PoseGraphFile> f = ReadPoseGraphFile("/nonexistent/graph.g2o");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), StatusCode::kNotFound);
}

slam::PoseGraph RandomGraph(std::mt19937& rng, uint32_t robots) {
  std::uniform_real_distribution<double> u(-10, 10);
  slam::PoseGraph g(slam::PoseGraph::Options{.align_components_on_merge = false});
  for (uint32_t r = 0; r < robots; ++r) {
    for (uint32_t i = 0; i < 20; ++i) {
      if (!g.AddNode({r, 3 * i + r}, Pose2(u(rng), u(rng), slam::WrapAngle(u(rng)))).ok()) {
        std::abort();
      }
    }
  }
  for (int k = 0; k < 60; ++k) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i) = u(rng);
    const Eigen::Matrix3d info = a * a.transpose() + Eigen::Matrix3d::Identity();
    const size_t from = rng() % g.num_nodes(),
                 to = (from + 1 + rng() % (g.num_nodes() - 1)) % g.num_nodes();
    const Pose2 z(u(rng), u(rng), slam::WrapAngle(u(rng)));
    if (k % 10 == 9) {
      if (!g.AddPrior(g.node(from).key, z, info).ok()) std::abort();
    } else if (!g.AddEdge(EdgeKind::kLoopClosure, g.node(from).key, g.node(to).key, z, info).ok()) {
      std::abort();
    }
  }
  return g;
}

void ExpectSameGraph(const slam::PoseGraph& a, const slam::PoseGraph& b) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_edges(), b.num_edges());
  for (size_t i = 0; i < a.num_nodes(); ++i) {
    EXPECT_TRUE(slam::ApproxEqual(a.node(i).estimate, b.node(i).estimate, 0, 0));
  }
  for (size_t k = 0; k < a.num_edges(); ++k) {
    const slam::GraphEdge &ea = a.edges()[k], &eb = b.edges()[k];
    EXPECT_EQ(ea.from, eb.from);
    EXPECT_EQ(ea.to, eb.to);
    EXPECT_EQ(ea.kind == EdgeKind::kPrior, eb.kind == EdgeKind::kPrior);
    EXPECT_TRUE(slam::ApproxEqual(ea.measurement, eb.measurement, 0, 0));
    EXPECT_EQ(ea.information, eb.information);
  }
  EXPECT_EQ(slam::TotalChi2(a), slam::TotalChi2(b));
}

TEST(G2oFormatTest, WriteThenReadReproducesTheGraphExactly) {
  std::mt19937 rng(61);
  for (int trial = 0; trial < 20; ++trial) {
    const slam::PoseGraph g = RandomGraph(rng, 1);
    ExpectSameGraph(g, ParseOk(FormatG2o(g)).graph);
  }
}

TEST(G2oFormatTest, ToroRoundTripAndRefusesPriors) {
  std::mt19937 rng(62);
  const slam::PoseGraph with_priors = RandomGraph(rng, 1);
  EXPECT_FALSE(FormatToro(with_priors).ok());
  slam::PoseGraph g(slam::PoseGraph::Options{.align_components_on_merge = false});
  for (const slam::GraphNode& n : with_priors.nodes())
    ASSERT_TRUE(g.AddNode(n.key, n.estimate).ok());
  for (const slam::GraphEdge& e : with_priors.edges()) {
    if (e.kind == EdgeKind::kPrior) continue;
    ASSERT_TRUE(g.AddEdge(e.kind, with_priors.node(e.from).key, with_priors.node(e.to).key,
                          e.measurement, e.information)
                    .ok());
  }
  const StatusOr<std::string> text = FormatToro(g);
  ASSERT_TRUE(text.ok());
  ExpectSameGraph(g, ParseOk(*text).graph);
}

TEST(G2oFormatTest, SeveralRobotsGetDenseIdsInKeyOrder) {
  std::mt19937 rng(63);
  const slam::PoseGraph g = RandomGraph(rng, 3);
  const std::vector<uint64_t> ids = FileVertexIds(g);
  for (size_t i = 0; i < g.num_nodes(); ++i) {
    for (size_t j = 0; j < g.num_nodes(); ++j) {
      EXPECT_EQ(ids[i] < ids[j], g.node(i).key < g.node(j).key);
    }
    EXPECT_LT(ids[i], g.num_nodes());
  }
  const PoseGraphFile back = ParseOk(FormatG2o(g));
  EXPECT_EQ(back.graph.num_nodes(), g.num_nodes());
  EXPECT_EQ(slam::TotalChi2(back.graph), slam::TotalChi2(g));
}

TEST(G2oFormatTest, WriteG2oCreatesAReadableFile) {
  std::mt19937 rng(64);
  const slam::PoseGraph g = RandomGraph(rng, 1);
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("g2o_format_test_" + std::to_string(::getpid()) + ".g2o");
  ASSERT_TRUE(WriteG2o(g, path).ok());
  const StatusOr<PoseGraphFile> back = ReadPoseGraphFile(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.ok());
  ExpectSameGraph(g, back->graph);
  EXPECT_FALSE(WriteG2o(g, "/nonexistent-dir/x.g2o").ok());
}

// The benchmark graphs kept in the repository (tests/data/posegraph/README.md). Missing files
// fail the tests below: they are part of the checkout, not an optional extra.
std::filesystem::path PublicGraphsDir() { return TAGFLEET_TEST_DATA_DIR "/posegraph"; }

// χ² of the public benchmark files at their file (or odometry-composed) vertices, as g2o itself
// reports it (tests/data/posegraph/README.md): the residual convention matches g2o's.
TEST(G2oFormatTest, Chi2OfPublicBenchmarksMatchesG2o) {
  const std::filesystem::path dir = PublicGraphsDir();
  const std::pair<const char*, double> g2o_chi2[] = {
      {"intel.g2o", 551.735731},       {"input_M3500_g2o.g2o", 2566667.66},
      {"city10000.g2o", 654162688.49}, {"MIT.g2o", 4414181662.52},
      {"CSAIL.g2o", 2218642.09},
  };
  for (const auto& [name, expected] : g2o_chi2) {
    const StatusOr<PoseGraphFile> f = ReadPoseGraphFile(dir / name);
    ASSERT_TRUE(f.ok()) << f.status().message();
    EXPECT_NEAR(slam::TotalChi2(f->graph), expected, 5e-9 * expected) << name;
  }
}

// From the default start, one optimisation reaches g2o's best χ² (REFERENCE.md) to 0.1 % on every
// public benchmark, including MIT and city10000 where plain LM from the file's vertices stalls.
TEST(G2oFormatTest, DefaultStartReachesReferenceChi2OnPublicBenchmarks) {
  const std::filesystem::path dir = PublicGraphsDir();
  const std::pair<const char*, double> reference[] = {
      {"intel.g2o", 45.0047}, {"input_M3500_g2o.g2o", 137.913}, {"city10000.g2o", 511.985},
      {"MIT.g2o", 41.1633},   {"CSAIL.g2o", 40.5551},
  };
  for (const auto& [name, chi2] : reference) {
    StatusOr<PoseGraphFile> f = ReadPoseGraphFile(dir / name);
    ASSERT_TRUE(f.ok()) << f.status().message();
    ASSERT_TRUE(slam::Initialize(f->graph, slam::kDefaultInitMethod).ok());
    const StatusOr<slam::OptimizerSummary> s = slam::Optimize(f->graph, slam::OptimizerOptions{});
    ASSERT_TRUE(s.ok() && s->usable) << name;
    EXPECT_LT(std::abs(s->final_chi2 - chi2), 1e-3 * chi2) << name << ": " << s->final_chi2;
  }
}

}  // namespace
}  // namespace tagfleet::io
