#include "method/outlier_injection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace tagfleet::method {
namespace {

using slam::EdgeKind;
using slam::Pose2;

// One robot along three 20 m aisle passes, 0.5 m apart: y = 0 (+x), y = 4 (+x), y = 0 (+x)
// again, then robot 1 along y = 8 (+x). Passes 1 and 3 are linked by 20 true closures, most
// with one information matrix and a few with another.
struct Aisles {
  static constexpr int kPerPass = 41;
  slam::PoseGraph graph;
  std::vector<std::optional<Pose2>> truth;
  Eigen::Matrix3d typical = Eigen::Vector3d(10, 10, 100).asDiagonal();

  Aisles() {
    const double ys[] = {0.0, 4.0, 0.0};
    for (int p = 0; p < 3; ++p)
      for (int i = 0; i < kPerPass; ++i) AddNode(0, p * kPerPass + i, Pose2(0.5 * i, ys[p], 0.0));
    for (int i = 0; i < kPerPass; ++i) AddNode(1, i, Pose2(0.5 * i, 8.0, 0.0));
    for (uint32_t i = 1; i < 3 * kPerPass; ++i)
      EXPECT_TRUE(graph
                      .AddEdge(EdgeKind::kOdometry, {0, i - 1}, {0, i},
                               truth[i - 1]->Between(*truth[i]), Eigen::Matrix3d::Identity())
                      .ok());
    for (uint32_t k = 0; k < 20; ++k) {
      const Eigen::Matrix3d info = k % 5 == 4 ? Eigen::Matrix3d(4 * typical) : typical;
      EXPECT_TRUE(graph
                      .AddEdge(EdgeKind::kLoopClosure, {0, 2 * k}, {0, 2 * k + 2 * kPerPass},
                               Pose2::Identity(), info)
                      .ok());
    }
  }
  void AddNode(uint32_t robot, int index, const Pose2& pose) {
    EXPECT_TRUE(graph.AddNode({robot, static_cast<uint32_t>(index)}, pose).ok());
    truth.push_back(pose);
  }
  const Pose2& TruthOf(size_t node) const { return *truth[node]; }
};

StatusOr<InjectionResult> Inject(const Aisles& a, OutlierKind kind, double fraction,
                                 uint64_t seed = 3) {
  OutlierInjectionOptions o;
  o.kind = kind;
  o.fraction = fraction;
  o.seed = seed;
  return InjectOutliers(a.graph, a.truth, o);
}

TEST(OutlierInjectionTest, FlipsLinkTheSamePlaceWithHeadingPi) {
  Aisles a;
  auto r = Inject(a, OutlierKind::kFlip, 0.3);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->requested, 6u);
  ASSERT_EQ(r->injected.size(), 6u);
  EXPECT_EQ(r->graph.num_edges(), a.graph.num_edges() + 6);
  for (const InjectedClosure& c : r->injected) {
    const slam::GraphEdge& e = r->graph.edges()[c.edge];
    EXPECT_EQ(c.kind, OutlierKind::kFlip);
    EXPECT_EQ(e.kind, EdgeKind::kLoopClosure);
    EXPECT_NEAR(std::abs(e.measurement.theta_rad), M_PI, 1e-12);
    EXPECT_LE(c.true_distance_m, 0.5);
    EXPECT_LE((a.TruthOf(e.from).translation() - a.TruthOf(e.to).translation()).norm(), 0.5);
    EXPECT_TRUE(e.information.isApprox(a.typical));
  }
}

TEST(OutlierInjectionTest, AliasesLinkTheNeighbouringAisle) {
  Aisles a;
  auto r = Inject(a, OutlierKind::kAlias, 0.5);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->injected.size(), 10u);
  for (const InjectedClosure& c : r->injected) {
    const slam::GraphEdge& e = r->graph.edges()[c.edge];
    EXPECT_TRUE(ApproxEqual(e.measurement, Pose2::Identity()));
    EXPECT_GE(c.true_distance_m, 3.0);
    EXPECT_LE(c.true_distance_m, std::hypot(6.0, 0.5));
    EXPECT_NEAR(std::abs(a.TruthOf(e.from).y_m - a.TruthOf(e.to).y_m), 4.0, 1e-9);
  }
}

TEST(OutlierInjectionTest, GroupsAgreeWithEachOther) {
  Aisles a;
  auto r = Inject(a, OutlierKind::kGroup, 0.8);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->injected.size(), 16u);
  std::map<int, std::vector<Eigen::Vector2d>> offsets;
  for (const InjectedClosure& c : r->injected) {
    ASSERT_EQ(c.kind, OutlierKind::kGroup);
    ASSERT_GE(c.group, 0);
    const slam::GraphEdge& e = r->graph.edges()[c.edge];
    offsets[c.group].push_back(a.TruthOf(e.to).translation() - a.TruthOf(e.from).translation());
  }
  for (const auto& [group, v] : offsets) {
    EXPECT_GE(v.size(), 3u);
    // One offset for the whole group (up to the search tolerance), so the closures agree.
    for (const Eigen::Vector2d& d : v) EXPECT_LE((d - v.front()).norm(), 1.0) << group;
    EXPECT_GE(v.front().norm(), 3.0);
  }
}

TEST(OutlierInjectionTest, MixedSplitsIntoThirdsAndIsSeeded) {
  Aisles a;
  auto r = Inject(a, OutlierKind::kMixed, 0.45);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->requested, 9u);
  std::map<OutlierKind, int> count;
  for (const InjectedClosure& c : r->injected) ++count[c.kind];
  EXPECT_EQ(count[OutlierKind::kFlip], 3);
  EXPECT_EQ(count[OutlierKind::kAlias], 3);
  EXPECT_EQ(count[OutlierKind::kGroup], 3);

  auto same = Inject(a, OutlierKind::kMixed, 0.45);
  auto other = Inject(a, OutlierKind::kMixed, 0.45, 4);
  ASSERT_TRUE(same.ok() && other.ok());
  bool differs = false;
  for (size_t i = 0; i < r->injected.size(); ++i) {
    const auto& e = r->graph.edges()[r->injected[i].edge];
    const auto& s = same->graph.edges()[same->injected[i].edge];
    const auto& o = other->graph.edges()[other->injected[i].edge];
    EXPECT_EQ(e.from, s.from);
    EXPECT_EQ(e.to, s.to);
    differs |= e.from != o.from || e.to != o.to;
  }
  EXPECT_TRUE(differs);
}

TEST(OutlierInjectionTest, NothingWithoutFractionOrTruth) {
  Aisles a;
  auto none = Inject(a, OutlierKind::kMixed, 0.0);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->injected.empty());
  EXPECT_EQ(none->graph.num_edges(), a.graph.num_edges());

  std::vector<std::optional<Pose2>> unknown(a.graph.num_nodes());
  OutlierInjectionOptions o;
  o.fraction = 0.3;
  auto blind = InjectOutliers(a.graph, unknown, o);
  ASSERT_TRUE(blind.ok());
  EXPECT_TRUE(blind->injected.empty());
  EXPECT_FALSE(InjectOutliers(a.graph, std::span(unknown).first(3), o).ok());
  o.fraction = 1.5;
  EXPECT_FALSE(o.Validate().ok());
  EXPECT_EQ(ParseOutlierKind("group"), OutlierKind::kGroup);
  EXPECT_FALSE(ParseOutlierKind("random").has_value());
}

}  // namespace
}  // namespace tagfleet::method
