#include "method/threshold_graph.h"

#include <gtest/gtest.h>

#include "method/dataset_runs.h"
#include "method/evaluation.h"
#include "method/method_config.h"
#include "method/method_test_util.h"

namespace tagfleet::method {
namespace {

std::unique_ptr<slam::MappingPipeline> Detect(const io::Dataset& data,
                                              const io::CalibrationSet& calib, double theta_s,
                                              double relaxation) {
  MethodConfig c;
  c.measure = slam::SimilarityMeasure::kSeq;
  c.theta_d_m = 1.0;
  c.theta_s = theta_s;
  c.relaxation = relaxation;
  c.loop_closure_loss = {};  // The paper's least squares.
  auto p = RunDetection(data, calib, c);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(p).value() : nullptr;
}

// Two robots in one supermarket, so that closures also join the robots' frames (components move
// on merge): the derived graph must still equal the pipeline's, edge for edge.
TEST(GraphAtThresholdTest, EqualsThePipelineRunAtThatThresholdAndRelaxation) {
  const io::CalibrationSet calib =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}});
  const io::Dataset data = testing::Simulated("supermarket", 3, 60.0, 2);
  auto low = Detect(data, calib, 0.2, 4.0);
  ASSERT_NE(low, nullptr);
  for (const double theta_s : {0.2, 0.5, 0.8}) {
    auto direct = Detect(data, calib, theta_s, 2.0);
    ASSERT_NE(direct, nullptr);
    StatusOr<ThresholdGraph> derived = GraphAtThreshold(*low, theta_s, 2.0);
    ASSERT_TRUE(derived.ok()) << derived.status().ToString();
    const slam::PoseGraph& a = direct->graph();
    const slam::PoseGraph& b = derived->graph;
    ASSERT_EQ(a.num_nodes(), b.num_nodes());
    ASSERT_EQ(a.num_edges(), b.num_edges()) << "theta_S " << theta_s;
    EXPECT_EQ(derived->closures.size(), direct->loop_closures().size());
    EXPECT_EQ(a.NumComponents(), b.NumComponents());
    for (size_t n = 0; n < a.num_nodes(); ++n) {
      EXPECT_EQ(a.node(n).key, b.node(n).key);
      EXPECT_TRUE(slam::ApproxEqual(a.node(n).estimate, b.node(n).estimate, 1e-9, 1e-9)) << n;
    }
    for (size_t e = 0; e < a.num_edges(); ++e) {
      const slam::GraphEdge& x = a.edges()[e];
      const slam::GraphEdge& y = b.edges()[e];
      EXPECT_EQ(x.kind, y.kind);
      EXPECT_EQ(x.from, y.from);
      EXPECT_EQ(x.to, y.to);
      EXPECT_TRUE(slam::ApproxEqual(x.measurement, y.measurement, 0.0, 0.0));
      EXPECT_LE((x.information - y.information).norm(), 1e-12 * x.information.norm()) << e;
    }
    for (size_t k = 0; k < derived->closures.size(); ++k) {
      const auto& d = low->loop_closures()[derived->closures[k]];
      const auto& r = direct->loop_closures()[k];
      EXPECT_EQ(d.query, r.query);
      EXPECT_EQ(d.match, r.match);
      EXPECT_EQ(d.similarity, r.similarity);
    }
  }
}

TEST(GraphAtThresholdTest, RejectsThresholdsBelowTheRunsAndBadRelaxation) {
  const io::CalibrationSet calib =
      testing::CorridorCalibration({{slam::SimilarityMeasure::kSeq, 1.0}});
  const io::Dataset data = testing::Simulated("supermarket", 1, 30.0);
  auto p = Detect(data, calib, 0.5, 4.0);
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(GraphAtThreshold(*p, 0.4, 4.0).ok());
  EXPECT_FALSE(GraphAtThreshold(*p, 1.5, 4.0).ok());
  EXPECT_FALSE(GraphAtThreshold(*p, 0.6, 0.0).ok());
  EXPECT_TRUE(GraphAtThreshold(*p, 0.5, 4.0).ok());
}

}  // namespace
}  // namespace tagfleet::method
