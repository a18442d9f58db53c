#include "slam/graph/node_key.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <unordered_set>

#include "slam/graph/disjoint_sets.h"

namespace tagfleet::slam {
namespace {

TEST(NodeKeyTest, OrdersByRobotThenIndex) {
  EXPECT_LT((NodeKey{0, 99}), (NodeKey{1, 0}));
  EXPECT_LT((NodeKey{2, 3}), (NodeKey{2, 4}));
  EXPECT_EQ((NodeKey{2, 3}), (NodeKey{2, 3}));
}

TEST(NodeKeyTest, ToStringNamesPoseAndRobot) {
  EXPECT_EQ((NodeKey{2, 7}).ToString(), "pose 7 of robot 2");
}

TEST(NodeKeyTest, HashSeparatesRobotAndIndex) {
  std::unordered_set<NodeKey, NodeKeyHash> keys;
  for (uint32_t r = 0; r < 20; ++r) {
    for (uint32_t i = 0; i < 20; ++i) keys.insert({r, i});
  }
  EXPECT_EQ(keys.size(), 400u);
}

TEST(DisjointSetsTest, UnionsMatchNaiveLabels) {
  std::mt19937 rng(3);
  DisjointSets sets;
  std::vector<int> label;
  for (int i = 0; i < 200; ++i) {
    sets.Add();
    label.push_back(i);
  }
  std::uniform_int_distribution<int> pick(0, 199);
  for (int step = 0; step < 150; ++step) {
    const int a = pick(rng), b = pick(rng);
    sets.Union(a, b);
    const int from = label[b], to = label[a];
    for (int& l : label) {
      if (l == from) l = to;
    }
    for (int k = 0; k < 20; ++k) {
      const int x = pick(rng), y = pick(rng);
      EXPECT_EQ(sets.Same(x, y), label[x] == label[y]);
    }
  }
  std::set<int> distinct(label.begin(), label.end());
  EXPECT_EQ(sets.NumSets(), distinct.size());
}

}  // namespace
}  // namespace tagfleet::slam
